"""SARSA (Rummery & Niranjan 1994; Sutton & Barto §6.4)."""

from __future__ import annotations

from collections.abc import Callable

from rewardlab.agents.config import TDConfig
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import run_td
from rewardlab.engine.kernel import SARSA
from rewardlab.envs.mdp import TabularMDP


def sarsa(
    mdp: TabularMDP,
    config: TDConfig | None = None,
    *,
    seed: int = 0,
    backend: str = "auto",
    trace: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> TrainResult:
    """SARSA (Rummery & Niranjan 1994; Sutton & Barto §6.4).

    Q(s,a) ← Q(s,a) + α [r + γ·Q(s',a') − Q(s,a)], a' the action actually taken next

    On-policy: it learns the values of the ε-greedy policy it follows, exploration included,
    so it prefers paths where a random step does little harm.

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
        SARSA,
        "sarsa",
        mdp,
        config or TDConfig(),
        seed=seed,
        backend=backend,
        trace=trace,
        progress=progress,
    )
