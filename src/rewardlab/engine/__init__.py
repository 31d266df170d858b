"""The engine: the TD kernel's one source (:mod:`~rewardlab.engine.kernel`) and its two engines.

It sits below the learners (:mod:`rewardlab.agents`) and knows nothing of them: it takes
a model's arrays, a learner's settings and the arrays to write. CPython runs the source
on lists; numba compiles the same source (:mod:`~rewardlab.engine.compile`). Importing
this package does not import numba; the kernel compiles on first use (and numba's disk
cache makes that a load, not a compile, in every later process).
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
    run(*_tiny_inputs())
    _warm_up_seconds.append(time.perf_counter() - started)
    return run


def warm_up_seconds() -> float:
    """Seconds this process spent importing numba and compiling (or loading) the kernel."""
    numba_td_kernel()
    return _warm_up_seconds[0]


def _tiny_inputs() -> tuple[Any, ...]:
    """Arguments typed exactly like a real run's (so numba compiles the signature real runs use)."""
    import numpy as np

    from rewardlab.engine.arrays import run_arrays, world_arrays
    from rewardlab.engine.kernel import Q_LEARNING, RNG_BLOCK, LearnerSettings
    from rewardlab.envs.mdp import TabularMDP

    mdp = TabularMDP(
        next_state=np.array([[[1]], [[1]]], dtype=np.int64),
        prob=np.ones((2, 1, 1)),
        reward=np.ones((2, 1, 1)),
        terminated=np.ones((2, 1, 1), dtype=bool),
        start=np.array([1.0, 0.0]),
    )
    learner = LearnerSettings(Q_LEARNING, np.zeros(1), False, 1.0, 0.1, 0.9, 100)
    run = run_arrays(Q_LEARNING, 2, 1, 1, q_init=0.0, trace=1)
    rng = np.random.default_rng(0)
    return world_arrays(mdp), learner, run, rng, RNG_BLOCK, 0, 1, 0


__all__ = ["numba_available", "numba_td_kernel", "warm_up_seconds"]
