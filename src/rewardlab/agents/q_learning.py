"""Q-learning (Watkins 1989; Sutton & Barto §6.5), the chapter's 8.8."""

from __future__ import annotations

from collections.abc import Callable

from rewardlab.agents.config import TDConfig
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import run_td
from rewardlab.engine.kernel import Q_LEARNING
from rewardlab.envs.mdp import TabularMDP


def q_learning(
    mdp: TabularMDP,
    config: TDConfig | None = None,
    *,
    seed: int = 0,
    backend: str = "auto",
    trace: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> TrainResult:
    """Q-learning (Watkins 1989; Sutton & Barto §6.5), the chapter's 8.8.

    Q(s,a) ← Q(s,a) + α [r + γ·max_a' Q(s',a') − Q(s,a)]

    Off-policy: it learns the values of the greedy policy while behaving ε-greedily, so it
    learns the shortest path even along a cliff edge it keeps falling off while exploring.

    Args:
        mdp: the environment's model.
        config: hyper-parameters (defaults: α 0.1, γ 0.9, ε 0.1, 500 episodes).
        seed: the same seed gives a bit-identical Q-table.
        backend: ``auto``, ``python`` or ``numba``.
        trace: how many single updates to record with their arithmetic.
        progress: called as ``progress(episodes_done, episodes)`` while training.

    Returns:
        The learned Q-table and the per-episode curves.

    Raises:
        ConfigError: a bad seed, backend or trace length.
    """
    return run_td(
        Q_LEARNING,
        "q_learning",
        mdp,
        config or TDConfig(),
        seed=seed,
        backend=backend,
        trace=trace,
        progress=progress,
    )
