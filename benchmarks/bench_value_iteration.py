"""Value iteration, before and after: ``python benchmarks/bench_value_iteration.py [repeats]``.

Both sides run in this one process on the open grids ``rewardlab bench`` plans on
(``S`` in one corner, ``G`` in the other, see ``rewardlab.batch.bench``), alternating, and
the medians are printed with their ratio. The baseline is a faithful copy of the sweep
as it was before the planner precomputed its gathers (commit 706d19d); it lives here
only, as the yardstick. The script also checks both give the same ``v``, ``q``, policy
and sweep count.
"""

from __future__ import annotations

import statistics
import sys
import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.gridworld import GridWorld
from rewardlab.envs.mazes import generate_maze
from rewardlab.envs.mdp import TabularMDP
from rewardlab.errors import ConvergenceError
from rewardlab.planning.greedy import TIE_TOLERANCE
from rewardlab.planning.result import PlanResult
from rewardlab.planning.value_iteration import check_gamma, q_from_v, value_iteration

SIDES = (50, 200)
MAZE_SIDE = 199
"""Also timed: a random maze (half its cells are wall) of this side."""
GAMMA = 0.9


def open_grid(side: int) -> TabularMDP:
    """The grid ``rewardlab bench`` times: open, start top left, goal bottom right."""
    rows = ["S" + "." * (side - 1), *["." * side] * (side - 2), "." * (side - 1) + "G"]
    return GridWorld.from_text("\n".join(rows)).mdp()


# --- the baseline: value iteration as it was (greedy policy inlined), copied unchanged ----


def baseline_value_iteration(
    mdp: TabularMDP,
    *,
    gamma: float = 0.9,
    tolerance: float = 1e-10,
    max_iterations: int = 100_000,
) -> PlanResult:
    gamma = check_gamma(gamma)
    backup = _BaselineBackup(mdp, gamma)
    v = np.zeros(mdp.n_states)
    terminal = mdp.terminal_mask
    for iteration in range(1, max_iterations + 1):
        v_new = backup.best(v)
        v_new[terminal] = 0.0
        delta = float(np.max(np.abs(v_new - v)))
        v = v_new
        if not np.isfinite(delta):
            break
        if delta <= tolerance:
            q = q_from_v(mdp, v, gamma)
            q[terminal] = 0.0
            return PlanResult(
                v, q, _baseline_greedy_policy(q, mdp), gamma, iteration, "value_iteration", mdp
            )
    raise ConvergenceError(f"value iteration did not converge in {max_iterations} sweeps")


def _baseline_greedy_policy(q: NDArray[np.float64], mdp: TabularMDP) -> NDArray[np.int64]:
    best = q.max(axis=1, keepdims=True)
    scale = np.maximum(1.0, np.abs(best))
    mask = q >= best - TIE_TOLERANCE * scale
    policy: NDArray[np.int64] = np.argmax(mask, axis=1).astype(np.int64)
    policy[mdp.terminal_mask] = -1
    return policy


class _BaselineBackup:
    def __init__(self, mdp: TabularMDP, gamma: float) -> None:
        order = (2, 1, 0)
        self.gamma = gamma
        self.next_state = np.ascontiguousarray(mdp.next_state.transpose(order))
        self.prob = np.ascontiguousarray(mdp.prob.transpose(order))
        self.reward = np.ascontiguousarray(mdp.reward.transpose(order))
        self.terminated = np.ascontiguousarray(mdp.terminated.transpose(order))
        self.certain = [bool(np.all(p == 1.0)) for p in self.prob]
        self.term = np.empty(self.next_state.shape[1:])
        self.q = np.empty(self.next_state.shape[1:])

    def best(self, v: NDArray[np.float64]) -> NDArray[np.float64]:
        term = self.term
        for k in range(self.next_state.shape[0]):
            np.take(v, self.next_state[k], out=term)
            np.copyto(term, 0.0, where=self.terminated[k])
            term *= self.gamma
            term += self.reward[k]
            if not self.certain[k]:
                term *= self.prob[k]
            if k == 0:
                self.q[...] = term
            else:
                self.q += term
        best: NDArray[np.float64] = np.max(self.q, axis=0)
        return best


# --- the measurement ----------------------------------------------------------------------


def _seconds(plan: Any, mdp: TabularMDP) -> float:
    started = time.perf_counter()
    plan(mdp, gamma=GAMMA)
    return time.perf_counter() - started


def same_results(mdp: TabularMDP) -> bool:
    """Whether both sides give the same values, policy and sweep count (to 1e-9)."""
    old = baseline_value_iteration(mdp, gamma=GAMMA)
    new = value_iteration(mdp, gamma=GAMMA)
    return (
        old.iterations == new.iterations
        and bool(np.max(np.abs(old.v - new.v), initial=0.0) <= 1e-9)
        and bool(np.max(np.abs(old.q - new.q), initial=0.0) <= 1e-9)
        and bool(np.array_equal(old.policy, new.policy))
    )


def compare(name: str, mdp: TabularMDP, repeats: int) -> dict[str, Any]:
    """Median seconds of each side on ``mdp``, timed alternately."""
    old, new = [], []
    for _ in range(repeats):
        old.append(_seconds(baseline_value_iteration, mdp))
        new.append(_seconds(value_iteration, mdp))
    return {
        "grid": name,
        "states": mdp.n_states,
        "sweeps": value_iteration(mdp, gamma=GAMMA).iterations,
        "old": statistics.median(old),
        "new": statistics.median(new),
        "same": same_results(mdp),
    }


def main(repeats: int = 15) -> None:
    print(f"value iteration, gamma={GAMMA}, median of {repeats} alternating runs")
    print(
        f"{'grid':>14} {'states':>7} {'sweeps':>6} {'old s':>9} {'new s':>9} {'old/new':>7}  same"
    )
    cases = [(f"open {side}×{side}", open_grid(side)) for side in SIDES]
    cases.append((f"maze {MAZE_SIDE}×{MAZE_SIDE}", generate_maze(MAZE_SIDE, MAZE_SIDE).mdp()))
    for name, mdp in cases:
        row = compare(name, mdp, repeats)
        print(
            f"{row['grid']:>14} {row['states']:>7} {row['sweeps']:>6} {row['old']:>9.4f} "
            f"{row['new']:>9.4f} {row['old'] / row['new']:>7.2f}  {row['same']}"
        )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 15)
