"""The precomputed sweep gives what the plain textbook sweep gives, sweep count and all."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

import rewardlab as rl
from rewardlab.envs.convert import as_mdp
from rewardlab.envs.mazes import generate_maze
from rewardlab.envs.mdp import TabularMDP
from rewardlab.planning.greedy import optimal_action_mask
from rewardlab.planning.value_iteration import q_from_v


def plain_value_iteration(
    mdp: TabularMDP, gamma: float, tolerance: float = 1e-10
) -> tuple[NDArray[np.float64], int]:
    """Value iteration spelled out over ``q_from_v``, with the terminal mask every sweep."""
    v = np.zeros(mdp.n_states)
    for iteration in range(1, 100_000):
        v_new = q_from_v(mdp, v, gamma).max(axis=1)
        v_new[mdp.terminal_mask] = 0.0
        delta = float(np.max(np.abs(v_new - v)))
        v = v_new
        if delta <= tolerance:
            return v, iteration
    raise AssertionError("the plain sweep did not converge")


def open_grid(side: int) -> TabularMDP:
    rows = ["S" + "." * (side - 1), *["." * side] * (side - 2), "." * (side - 1) + "G"]
    return rl.GridWorld.from_text("\n".join(rows)).mdp()


CASES = {
    "chapter": lambda: as_mdp("chapter"),
    "maze": lambda: as_mdp("maze"),
    "slippery": lambda: as_mdp("slippery"),
    "line-danger": lambda: as_mdp("line-danger"),
    "slippery chapter, danger ends": lambda: rl.load_map("chapter", slip=0.2, danger="end").mdp(),
    "open 30×30": lambda: open_grid(30),
    "random maze 31×31": lambda: generate_maze(31, 31, seed=3).mdp(),
}


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("gamma", [0.5, 0.9, 0.99])
def test_same_values_and_sweeps_as_the_plain_sweep(name: str, gamma: float) -> None:
    mdp = CASES[name]()
    v, sweeps = plain_value_iteration(mdp, gamma)
    plan = rl.value_iteration(mdp, gamma=gamma)
    assert plan.iterations == sweeps
    np.testing.assert_allclose(plan.v, v, rtol=0, atol=1e-12)
    q = q_from_v(mdp, v, gamma)
    q[mdp.terminal_mask] = 0.0
    np.testing.assert_allclose(plan.q, q, rtol=0, atol=1e-12)
    assert np.all(plan.v[mdp.terminal_mask] == 0.0)


def test_values_come_back_in_state_order_when_walls_are_renumbered() -> None:
    world = generate_maze(15, 15, seed=1)
    mdp = world.mdp()
    assert mdp.terminal_mask.any() and not mdp.terminal_mask[: mdp.n_states // 2].all()
    plan = rl.value_iteration(mdp, gamma=0.9)
    v, _ = plain_value_iteration(mdp, 0.9)
    assert np.array_equal(plan.v == 0.0, v == 0.0)
    assert plan.v[mdp.start_state] == pytest.approx(v[mdp.start_state], abs=1e-12)


def test_an_outcome_leading_outside_the_states_is_refused() -> None:
    good = as_mdp("chapter")
    next_state = good.next_state.copy()
    next_state[0, 0, 0] = good.n_states
    bad = TabularMDP(
        next_state=next_state,
        prob=good.prob.copy(),
        reward=good.reward.copy(),
        terminated=good.terminated.copy(),
        start=good.start.copy(),
    )
    with pytest.raises(rl.ConfigError, match="outside the"):
        rl.value_iteration(bad)


def test_the_sweep_limit_still_raises() -> None:
    with pytest.raises(rl.ConvergenceError, match="did not converge in 3 sweeps"):
        rl.value_iteration(open_grid(30), gamma=0.99, max_iterations=3)


def test_optimal_action_mask_matches_numpys_row_max() -> None:
    rng = np.random.default_rng(0)
    q = rng.integers(-3, 3, size=(500, 4)).astype(np.float64)
    q[::7, 1] = q[::7, 0] + 1e-12  # near ties count as ties
    q[::11] = 0.0
    q[::13, 2] = -0.0
    best = q.max(axis=1, keepdims=True)
    expected = q >= best - 1e-9 * np.maximum(1.0, np.abs(best))
    assert np.array_equal(optimal_action_mask(q), expected)
