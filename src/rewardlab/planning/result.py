"""What a planner returns: values, Q-values and a greedy policy, all exact."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.mdp import TabularMDP

TIE_TOLERANCE = 1e-9
"""Q-values this close count as equally good when deciding which actions are optimal."""


@dataclass(frozen=True, eq=False)
class PlanResult:
    """Exact values of an MDP under a discount ``gamma``."""

    v: NDArray[np.float64]
    """State values, shape ``(n_states,)``."""
    q: NDArray[np.float64]
    """Action values, shape ``(n_states, n_actions)``."""
    policy: NDArray[np.int64]
    """Greedy action per state (the first of equal best ones); −1 for terminal and wall states."""
    gamma: float
    iterations: int
    algorithm: str
    mdp: TabularMDP

    def optimal_actions(self, tolerance: float = TIE_TOLERANCE) -> NDArray[np.bool_]:
        """Which actions are optimal in each state, shape ``(n_states, n_actions)``."""
        return optimal_action_mask(self.q, tolerance)

    def policy_list(self) -> list[int | None]:
        """The policy with ``None`` where nothing is decided (JSON ``null``)."""
        return [None if a < 0 else int(a) for a in self.policy]

    def to_dict(self) -> dict[str, Any]:
        """The one JSON form of a plan (``solve --json``, ``POST /api/solve``).

        ``v``, ``q``, ``policy`` as DESIGN.md's JSON and how they were computed; ``path`` is
        the list of states the optimal walk visits and ``rollout`` the whole walk, as in a
        training run's :meth:`~rewardlab.agents.result.TrainResult.to_dict`.
        """
        # paths imports this module (for the tie tolerance), so it is imported here.
        from rewardlab.planning.paths import greedy_rollout

        walk = greedy_rollout(self.mdp, self.q, exact=True)
        return {
            "algorithm": self.algorithm,
            "gamma": self.gamma,
            "iterations": self.iterations,
            "v": [float(x) for x in self.v],
            "q": [[float(x) for x in row] for row in self.q],
            "policy": self.policy_list(),
            "path": walk.states,
            "rollout": walk.to_dict(),
        }


def optimal_action_mask(
    q: NDArray[np.float64], tolerance: float = TIE_TOLERANCE
) -> NDArray[np.bool_]:
    """Actions whose value is within ``tolerance`` (relative to scale) of the best."""
    best = _row_max(q)[:, None]
    scale = np.maximum(1.0, np.abs(best))
    return np.asarray(q >= best - tolerance * scale)


def _row_max(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """``q.max(axis=1)``, column by column: numpy reduces a short last axis ~20× slower."""
    if q.shape[1] == 0:
        empty: NDArray[np.float64] = q.max(axis=1)  # numpy's own error for no actions
        return empty
    best = q[:, 0].copy()
    for a in range(1, q.shape[1]):
        np.maximum(best, q[:, a], out=best)
    return best


def greedy_policy(q: NDArray[np.float64], mdp: TabularMDP) -> NDArray[np.int64]:
    """First best action per state, −1 where the state is terminal or a wall."""
    policy: NDArray[np.int64] = np.argmax(optimal_action_mask(q), axis=1).astype(np.int64)
    policy[mdp.terminal_mask] = -1
    return policy
