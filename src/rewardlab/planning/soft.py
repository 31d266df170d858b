"""The world as a robot that keeps exploring lives in it: every move random with chance ε.

An on-policy learner (SARSA, Expected SARSA, Monte Carlo control) with a constant ε learns
the values of the ε-greedy policy it follows, exploration included. Those are the optimal
values of this world, where the chosen move is made with probability ``1 − ε`` and a
uniformly random one otherwise (Sutton & Barto §5.4 and §6.4): beside a cliff its best
route keeps a step away from the edge, though the world without exploring is best walked
along it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.mdp import TabularMDP


def exploring_world(mdp: TabularMDP, epsilon: float) -> TabularMDP:
    """``mdp`` where each move is the chosen one with probability ``1 − ε + ε/A`` and each
    other action with ``ε/A``: one outcome slot per (action, outcome) pair."""
    n_states, n_actions, n_outcomes = mdp.next_state.shape
    mix = np.full((n_actions, n_actions), epsilon / n_actions)
    mix[np.diag_indices(n_actions)] += 1.0 - epsilon
    # Chosen action a, then the action b really made, then b's own outcome k.
    prob = np.einsum("ab,sbk->sabk", mix, mdp.prob).reshape(n_states, n_actions, -1)

    def spread(array: NDArray[Any]) -> NDArray[Any]:
        """Each action's outcomes, repeated under every chosen action."""
        every = np.broadcast_to(array[:, None], (n_states, n_actions, n_actions, n_outcomes))
        return every.reshape(n_states, n_actions, -1).copy()

    return TabularMDP(
        next_state=spread(mdp.next_state),
        prob=prob,
        reward=spread(mdp.reward),
        terminated=spread(mdp.terminated),
        start=mdp.start.copy(),
        event=None if mdp.event is None else spread(mdp.event),
        ending=spread(mdp.endings),
        terminal=mdp.terminal,
        blocked=mdp.blocked,
        shape=mdp.shape,
        action_names=mdp.action_names,
        max_steps=mdp.max_steps,
        name=f"{mdp.name} (ε = {epsilon:g})",
        line=mdp.line,
    )
