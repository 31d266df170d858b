"""Compile :mod:`rewardlab.agents.kernel` with numba, helpers and all.

The kernel's source calls its helpers (``uniform``, ``greedy``, …) by global name. numba
resolves globals when it compiles, so each function is rebuilt over a namespace where
those names are already compiled: one source, two engines.
"""

from __future__ import annotations

import types
from typing import Any

import numba

from rewardlab.agents import kernel

HELPERS = ("uniform", "greedy", "choose", "best_value", "expected_value")


def _refill(buf: Any, rng: Any) -> None:
    buf[:] = rng.random(buf.shape[0])


def compile_kernel() -> Any:
    """``td_kernel`` compiled with its helpers (cached on disk by numba)."""
    namespace: dict[str, Any] = dict(vars(kernel))
    namespace["refill"] = numba.njit(cache=True)(_refill)
    for name in HELPERS:
        namespace[name] = numba.njit(cache=True, inline="always")(
            _rebind(getattr(kernel, name), namespace)
        )
    return numba.njit(cache=True)(_rebind(kernel.td_kernel, namespace))


def _rebind(function: Any, namespace: dict[str, Any]) -> Any:
    """A copy of ``function`` whose globals are ``namespace``."""
    copy = types.FunctionType(
        function.__code__, namespace, function.__name__, function.__defaults__, function.__closure__
    )
    copy.__qualname__ = function.__qualname__
    copy.__module__ = function.__module__
    copy.__doc__ = function.__doc__
    return copy


__all__ = ["compile_kernel"]
