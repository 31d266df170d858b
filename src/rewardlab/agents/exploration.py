"""Exploration schedules (8.6, 8.15): how much the robot tries new actions, episode by episode.

- ``constant``: the same ε throughout.
- ``linear``: ε falls in a straight line to ``epsilon_min`` over ``decay_fraction`` of the
  episodes, then stays there ("reduce exploration over time", 8.15).
- ``exponential``: ε shrinks by the same factor every episode, reaching the floor at the
  same point.
- ``random``: always a random action, the chapter's 8.13 trainer (Q-learning still learns
  the greedy values, because it is off-policy).
- ``softmax``: no ε; actions are drawn with probability ∝ exp(Q / τ).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from rewardlab.agents.config import TDConfig


def epsilon_per_episode(config: TDConfig) -> NDArray[np.float64]:
    """The ε each episode uses, shape ``(episodes,)`` (zeros for softmax)."""
    n = config.episodes
    t = np.arange(n, dtype=np.float64)
    horizon = max(1.0, config.decay_fraction * n)
    if config.schedule == "constant":
        return np.full(n, config.epsilon)
    if config.schedule == "random":
        return np.ones(n)
    if config.schedule == "softmax":
        return np.zeros(n)
    floor = config.epsilon_min
    if config.schedule == "linear":
        return np.maximum(floor, config.epsilon - (config.epsilon - floor) * t / horizon)
    if config.epsilon == 0.0:
        return np.zeros(n)
    rate = (max(floor, 1e-12) / config.epsilon) ** (1.0 / horizon)
    decayed: NDArray[np.float64] = np.maximum(floor, config.epsilon * rate**t)
    return decayed
