"""Which actions are best in each state: ties within a tolerance, and the greedy policy."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.mdp import TabularMDP

TIE_TOLERANCE = 1e-9
"""Q-values this close count as equally good when deciding which actions are optimal."""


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
