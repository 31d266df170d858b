"""Which states can reach an end: for starting policy iteration and judging greedy policies."""

from __future__ import annotations

from collections import deque

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.mdp import TabularMDP


def policy_toward_an_end(mdp: TabularMDP) -> NDArray[np.int64]:
    """An action per state on a fewest-moves route to an episode's end, where there is one.

    A breadth-first search backwards from the moves that can end an episode; states with
    no route keep action 0. With γ = 1 this is a policy that policy evaluation can value
    (always action 0 may bump into a wall forever).
    """
    possible = mdp.prob > 0
    policy = np.zeros(mdp.n_states, dtype=np.int64)
    ends_here = np.any(mdp.terminated & possible, axis=2)
    done = ends_here.any(axis=1)
    policy[done] = np.argmax(ends_here[done], axis=1)
    # Edges (state, action) → next state along moves that do not end the episode.
    source, action, _ = np.nonzero(possible & ~mdp.terminated)
    target = mdp.next_state[possible & ~mdp.terminated]
    order = np.argsort(target, kind="stable")
    source, action, target = source[order], action[order], target[order]
    bounds = np.searchsorted(target, np.arange(mdp.n_states + 1))
    queue = deque(np.flatnonzero(done).tolist())
    while queue:
        state = queue.popleft()
        for edge in range(bounds[state], bounds[state + 1]):
            before = int(source[edge])
            if not done[before]:
                done[before] = True
                policy[before] = action[edge]
                queue.append(before)
    return policy


def can_end(mdp: TabularMDP, policy: NDArray[np.int64]) -> bool:
    """Whether following ``policy`` from the start can end an episode at all."""
    actions = np.where(policy < 0, 0, policy)
    rows = np.arange(mdp.n_states)
    chosen_prob = mdp.prob[rows, actions] > 0
    chosen_end = mdp.terminated[rows, actions] & chosen_prob
    seen = mdp.start > 0
    frontier = seen.copy()
    while frontier.any():
        if chosen_end[frontier].any():
            return True
        following = np.zeros(mdp.n_states, dtype=bool)
        following[mdp.next_state[rows, actions][frontier][chosen_prob[frontier]]] = True
        frontier = following & ~seen
        seen |= following
    return False
