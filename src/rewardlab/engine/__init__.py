"""The numba fast path: the same kernels as :mod:`rewardlab.engine.kernel`, compiled.

Importing this package does not import numba; the kernels compile on first use (and
numba's disk cache makes that a load, not a compile, in every later process).
"""

from __future__ import annotations

import importlib.util
import time
from functools import cache
from typing import Any

_warm_up_seconds: list[float] = []


def numba_available() -> bool:
    """Whether the numba backend can run here (numba is installed)."""
    return importlib.util.find_spec("numba") is not None


@cache
def numba_td_kernel() -> Any:
    """The TD kernel compiled by numba and already run once, so calls time training only.

    ``NUMBA_DISABLE_JIT=1`` makes this the kernel's Python source.
    """
    started = time.perf_counter()
    from rewardlab.engine.compile import compile_kernel

    run = compile_kernel()
    run(**_tiny_inputs())
    _warm_up_seconds.append(time.perf_counter() - started)
    return run


def warm_up_seconds() -> float:
    """Seconds this process spent importing numba and compiling (or loading) the kernel."""
    numba_td_kernel()
    return _warm_up_seconds[0]


def _tiny_inputs() -> dict[str, Any]:
    """Inputs typed exactly like a real run's (so numba compiles the signature real runs use)."""
    import numpy as np

    from rewardlab.agents.config import TDConfig
    from rewardlab.agents.runner import kernel_inputs, training_rng
    from rewardlab.engine import kernel
    from rewardlab.envs.mdp import TabularMDP

    mdp = TabularMDP(
        next_state=np.array([[[1]], [[1]]], dtype=np.int64),
        prob=np.ones((2, 1, 1)),
        reward=np.ones((2, 1, 1)),
        terminated=np.ones((2, 1, 1), dtype=bool),
        start=np.array([1.0, 0.0]),
    )
    return kernel_inputs(kernel.Q_LEARNING, mdp, TDConfig(episodes=1), training_rng(0), 1)


__all__ = ["numba_available", "numba_td_kernel", "warm_up_seconds"]
