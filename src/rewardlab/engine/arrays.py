"""The kernel's three input groups, built from a :class:`~rewardlab.envs.mdp.TabularMDP`.

Both engines take the same groups: NumPy arrays for numba, and the same groups turned
into Python lists (:func:`as_lists`) for CPython, which indexes lists several times
faster than arrays.
"""

from __future__ import annotations

from typing import Any, TypeVar

import numpy as np

from rewardlab.engine.kernel import (
    DOUBLE_Q,
    RNG_BLOCK,
    TRACE_FLOATS,
    TRACE_INTS,
    LearnerSettings,
    RunArrays,
    WorldArrays,
)
from rewardlab.envs.mdp import TabularMDP

Group = TypeVar("Group", WorldArrays, LearnerSettings, RunArrays)


def world_arrays(mdp: TabularMDP) -> WorldArrays:
    """The model flattened for the kernel; a start that is certain needs no draw."""
    return WorldArrays(
        next_state=mdp.next_state.ravel(),
        cum_prob=np.cumsum(mdp.prob, axis=2).ravel(),
        reward=mdp.reward.ravel(),
        terminated=mdp.terminated.ravel(),
        ending=mdp.endings.ravel(),
        n_states=mdp.n_states,
        n_actions=mdp.n_actions,
        n_outcomes=mdp.n_outcomes,
        start_state=mdp.start_state if mdp.start.max() == 1.0 else -1,
        start_cum=np.cumsum(mdp.start),
    )


def run_arrays(
    algo: int, n_states: int, n_actions: int, episodes: int, *, q_init: float, trace: int
) -> RunArrays:
    """Fresh outputs for a run of ``episodes``, Q starting at ``q_init`` everywhere."""
    n_pairs = n_states * n_actions
    q = np.full(n_pairs * (3 if algo == DOUBLE_Q else 1), q_init)
    if algo == DOUBLE_Q:
        # The third table is the sum of the first two, which the behaviour policy reads.
        q[2 * n_pairs :] = 2 * q_init
    return RunArrays(
        q=q,
        returns=np.zeros(episodes),
        lengths=np.zeros(episodes, dtype=np.int64),
        endings=np.zeros(episodes, dtype=np.int8),
        explored=np.zeros(episodes, dtype=np.int64),
        trace_ints=np.zeros(trace * TRACE_INTS, dtype=np.int64),
        trace_floats=np.zeros(trace * TRACE_FLOATS),
        buf=np.zeros(RNG_BLOCK),
    )


def as_lists(group: Group) -> Group:
    """The same group with every array as a Python list (for the CPython engine)."""
    fields: dict[str, Any] = {
        name: value.tolist() if isinstance(value, np.ndarray) else value
        for name, value in group._asdict().items()
    }
    return type(group)(**fields)
