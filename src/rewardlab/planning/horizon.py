"""What acting greedily earns, exactly, within the time limit: the greedy curve's numbers.

A training return mixes what the robot knows with the random moves it makes while it
explores, so on its own it can tell the opposite of the lesson (on ``two-goals`` a robot
that never explores scores better than one that found the +7 route). These numbers are
the greedy policy's alone: no exploration, ties split evenly between the best moves (the
lab breaks them at random), every slip weighed by its probability, and the episode cut
off by the same step cap as training. Nothing is sampled, so the same table always gives
the same numbers.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.mdp import ENDINGS, Ending, TabularMDP
from rewardlab.planning.greedy import optimal_action_mask


@dataclass(frozen=True)
class GreedyOutcome:
    """Acting greedily on one Q-table from the start, for at most ``steps`` moves."""

    expected_return: float
    """The expected undiscounted total reward (as a training return is counted)."""
    expected_steps: float
    """The expected number of moves before the episode ends or the step cap stops it."""
    chances: dict[str, float]
    """The probability of each ending (:class:`~rewardlab.envs.mdp.Ending` labels); they sum
    to 1, the time limit taking what is left."""

    @property
    def success(self) -> float:
        """The chance of reaching the goal."""
        return self.chances[Ending.GOAL.label]


def greedy_outcomes(
    mdp: TabularMDP, tables: Sequence[NDArray[np.float64]], steps: int
) -> list[GreedyOutcome]:
    """:class:`GreedyOutcome` of each Q-table in ``tables`` (all at once: one pass per step).

    A table of zeros ties every move everywhere: its outcome is a random walk's.

    Backward induction over the horizon: ``X_h(s) = Σ_a π(a|s) Σ_k p_k [x_k + (not ended)
    X_{h−1}(s'_k)]`` where ``x`` is the reward and, for the chances, whether the outcome
    ends in each way; ``π`` splits evenly between the best actions of the table (within
    :data:`~rewardlab.planning.greedy.TIE_TOLERANCE`). It stops early once nothing changes
    (every greedy walk has ended by then).
    """
    if not tables:
        return []
    from scipy import sparse

    policy = np.stack([optimal_action_mask(np.asarray(q, dtype=np.float64)) for q in tables])
    policy = policy / policy.sum(axis=2, keepdims=True)  # (P, S, A)
    possible = mdp.prob
    # Column 0 the expected reward, then the chance of ending in each way (ENDINGS[1:]), and
    # last the move itself (one more step taken).
    immediate = np.ones((*mdp.next_state.shape[:2], len(ENDINGS) + 1))
    immediate[..., 0] = (possible * mdp.reward).sum(axis=2)
    for column, ending in enumerate(ENDINGS[1:], start=1):
        immediate[..., column] = (possible * (mdp.endings == ending)).sum(axis=2)
    n_tables, n_states = policy.shape[:2]
    base = np.einsum("psa,sac->psc", policy, immediate).reshape(n_tables * n_states, -1)
    # One sparse matrix for all the tables at once: row (p, s) holds the chance of going on
    # from s to each s' under table p's greedy policy.
    going_on = policy[..., None] * (possible * ~mdp.terminated)[None]  # (P, S, A, K)
    rows = np.broadcast_to(np.arange(n_tables * n_states).reshape(n_tables, n_states, 1, 1),
                           going_on.shape)
    offsets = (np.arange(n_tables) * n_states).reshape(n_tables, 1, 1, 1)
    columns = offsets + mdp.next_state[None]
    kept = going_on > 0
    size = n_tables * n_states
    move = sparse.csr_matrix(
        (going_on[kept], (rows[kept], columns[kept])), shape=(size, size)
    )
    values = np.zeros_like(base)
    for _ in range(steps):
        updated = base + move @ values
        if np.array_equal(updated, values):
            break
        values = updated
    values = values.reshape(n_tables, n_states, -1)
    at_start = np.einsum("s,psc->pc", mdp.start, values)
    outcomes = []
    for row in at_start:
        chances = {ending.label: float(row[i]) for i, ending in enumerate(ENDINGS) if i}
        chances[Ending.TIME_LIMIT.label] = max(0.0, 1.0 - sum(chances.values()))
        outcomes.append(GreedyOutcome(float(row[0]), float(row[-1]), chances))
    return outcomes
