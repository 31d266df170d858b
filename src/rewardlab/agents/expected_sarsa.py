"""Expected SARSA (van Seijen et al. 2009; Sutton & Barto §6.6)."""

from __future__ import annotations

from collections.abc import Callable

from rewardlab.agents.config import TDConfig
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import run_td
from rewardlab.engine.kernel import EXPECTED_SARSA
from rewardlab.envs.mdp import TabularMDP


def expected_sarsa(
    mdp: TabularMDP,
    config: TDConfig | None = None,
    *,
    seed: int = 0,
    backend: str = "auto",
    trace: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> TrainResult:
    """Expected SARSA (van Seijen et al. 2009; Sutton & Barto §6.6).

    Q(s,a) ← Q(s,a) + α [r + γ·Σ_a' π(a'|s') Q(s',a') − Q(s,a)]

    Like SARSA but averages over the next action instead of sampling it, which removes
    that source of noise.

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
        EXPECTED_SARSA,
        "expected_sarsa",
        mdp,
        config or TDConfig(),
        seed=seed,
        backend=backend,
        trace=trace,
        progress=progress,
    )
