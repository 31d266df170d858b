"""Double Q-learning (van Hasselt 2010; Sutton & Barto §6.7)."""

from __future__ import annotations

from collections.abc import Callable

from rewardlab.agents.config import TDConfig
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import run_td
from rewardlab.engine.kernel import DOUBLE_Q
from rewardlab.envs.mdp import TabularMDP


def double_q(
    mdp: TabularMDP,
    config: TDConfig | None = None,
    *,
    seed: int = 0,
    backend: str = "auto",
    trace: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> TrainResult:
    """Double Q-learning (van Hasselt 2010; Sutton & Barto §6.7).

    Q₁(s,a) ← Q₁(s,a) + α [r + γ·Q₂(s', argmax_a' Q₁(s',a')) − Q₁(s,a)]

    (or with the tables swapped, decided by a coin flip at every step).

    One table picks the best next action, the other values it, which removes Q-learning's
    maximisation bias; it acts ε-greedily on Q₁ + Q₂ and returns their mean.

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
        DOUBLE_Q,
        "double_q",
        mdp,
        config or TDConfig(),
        seed=seed,
        backend=backend,
        trace=trace,
        progress=progress,
    )
