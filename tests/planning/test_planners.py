"""Planners against numbers worked out by hand and against an independent implementation."""

from __future__ import annotations

import numpy as np
import pytest

import rewardlab as rl
from tests.reference import reference_outcomes, reference_values, reference_values_from_outcomes

LINE_Q_STAR = [[3.122, 4.58], [3.122, 6.2], [4.58, 8.0], [6.2, 10.0], [0.0, 0.0]]


def test_line_world_q_star() -> None:
    plan = rl.value_iteration(rl.LineWorld(), gamma=0.9)
    np.testing.assert_allclose(plan.q, LINE_Q_STAR, rtol=0, atol=1e-12)
    assert plan.policy_list() == [1, 1, 1, 1, None]


def test_chapter_start_value_is_eight_moves_to_the_goal() -> None:
    plan = rl.value_iteration("chapter", gamma=0.9)
    eight_moves = sum(-(0.9**t) for t in range(7)) + 0.9**7 * 10
    assert plan.v[0] == pytest.approx(eight_moves, abs=1e-9)
    assert plan.v[0] == pytest.approx(-0.434062, abs=1e-6)


@pytest.mark.parametrize("name", ["chapter", "classroom", "detour", "two-goals", "maze"])
def test_every_built_in_map_matches_the_reference(name: str) -> None:
    world = rl.load_map(name)
    plan = rl.value_iteration(world, gamma=0.9)
    n_cols = world.shape[1]
    for (r, c), value in reference_values("\n".join(world.rows()), 0.9).items():
        assert plan.v[r * n_cols + c] == pytest.approx(value, abs=1e-6)


@pytest.mark.parametrize("name", ["chapter", "slippery", "maze", "line-danger"])
def test_policy_iteration_agrees_with_value_iteration(name: str) -> None:
    by_values = rl.value_iteration(name, gamma=0.9)
    by_policies = rl.policy_iteration(name, gamma=0.9)
    assert np.max(np.abs(by_values.v - by_policies.v)) < 1e-8
    decided = by_values.policy >= 0
    chosen = by_policies.policy[decided]
    assert np.all(by_values.optimal_actions()[decided][np.arange(len(chosen)), chosen])


def test_policy_evaluation_of_always_right_on_the_line() -> None:
    plan = rl.policy_evaluation(rl.LineWorld(), np.ones(5, dtype=int), gamma=0.9)
    assert plan.v.tolist() == pytest.approx([4.58, 6.2, 8.0, 10.0, 0.0], abs=1e-9)


def test_detour_through_danger_is_optimal_only_while_danger_is_cheap() -> None:
    cheap = rl.value_iteration("detour", gamma=0.9)
    assert cheap.policy[0] == int(rl.Action.DOWN)  # straight through the danger row
    costly = rl.value_iteration(rl.load_map("detour", rewards=rl.Rewards(danger=-20)), gamma=0.9)
    assert costly.policy[0] == int(rl.Action.RIGHT)


def test_gamma_out_of_range_is_refused() -> None:
    with pytest.raises(rl.ConfigError, match=r"gamma must be in \[0, 1\], got 1.5"):
        rl.value_iteration("chapter", gamma=1.5)


def test_divergence_is_reported_not_hidden() -> None:
    wandering_pays = rl.load_map("chapter", rewards=rl.Rewards(step=1.0, wall=1.0))
    with pytest.raises(
        rl.ConvergenceError, match="with gamma = 1 every episode must be able to end"
    ):
        rl.value_iteration(wandering_pays, gamma=1.0, max_iterations=500)


@pytest.mark.parametrize(
    ("name", "gamma", "rules"),
    [
        (
            "cliff",
            1.0,
            {"danger_mode": "restart", "goal": -1, "step": -1, "wall": -1, "danger": -100},
        ),
        (
            "slippery",
            0.99,
            {"slip": 2 / 3, "danger_mode": "end", "goal": 1, "step": 0, "wall": 0, "danger": 0},
        ),
        ("chapter", 0.9, {"slip": 0.2, "danger_mode": "end"}),
    ],
)
def test_slip_and_danger_modes_match_the_reference(name: str, gamma: float, rules: dict) -> None:  # type: ignore[type-arg]
    world = rl.load_map(name)
    if name == "chapter":
        world = rl.load_map(name, slip=0.2, danger="end")
    plan = rl.value_iteration(world, gamma=gamma)
    expected = reference_values_from_outcomes(
        reference_outcomes("\n".join(world.rows()), **rules), gamma
    )
    for state, value in expected.items():
        assert plan.v[state] == pytest.approx(value, abs=1e-8)
