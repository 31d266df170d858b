"""Compile :mod:`rewardlab.engine.kernel` with numba, helpers and all.

The kernel's source calls its helpers (``pick_action``, ``best_value``, …) by global
name. numba resolves globals when it compiles, so each function is rebuilt over a
namespace where those names are already compiled: one source, two engines. numba's disk
cache (``cache=True``) keys each function by its source file and name, so a second
process loads the machine code instead of compiling it.

Everything is compiled with ``_nrt=False`` (no reference counting): the kernel only
reads and writes arrays its caller owns and allocates nothing, and numba otherwise
increments and decrements the counts of ``q`` and ``buf`` at every inlined helper call,
which cost more than the step itself (measured on FrozenLake 8×8: about 29 M steps/s with
counting, 55 M without). Everything is also compiled ``nogil=True`` (see ``_OPTIONS``).
"""

from __future__ import annotations

import types
from typing import Any

import numba

from rewardlab.engine import kernel

HELPERS = (
    "best_value",
    "pick_greedy",
    "pick_action",
    "expected_value",
    "draw_start",
    "draw_outcome",
    "td_update",
)
"""In dependency order: each is compiled after the helpers it calls."""


_OPTIONS: dict[str, Any] = {"cache": True, "_nrt": False, "nogil": True}
"""``nogil``: the compiled kernel lets go of the GIL, so the web lab's training threads run
in parallel with each other and with the threads answering requests."""
_CACHE_TAG = "nogil"
"""Part of each compiled function's qualified name. numba's disk cache is keyed by source
file and qualified name, not by compile options: without a new name, a cache written
before ``nogil`` was set would be loaded, and that machine code holds the GIL."""


def _top_up(buf: Any, at: int, rng: Any) -> int:
    # One number at a time: without reference counting the kernel must not allocate, and
    # PCG64 yields the same doubles one by one as in a block.
    rest = buf.shape[0] - at
    for i in range(rest):
        buf[i] = buf[at + i]
    for i in range(rest, buf.shape[0]):
        buf[i] = rng.random()
    return 0


def compile_kernel() -> Any:
    """``td_kernel`` compiled with its helpers (cached on disk by numba)."""
    namespace: dict[str, Any] = dict(vars(kernel))
    namespace["top_up"] = numba.njit(**_OPTIONS)(_top_up)
    for name in HELPERS:
        helper = _rebind(getattr(kernel, name), namespace)
        namespace[name] = numba.njit(inline="always", **_OPTIONS)(helper)
    return numba.njit(**_OPTIONS)(_rebind(kernel.td_kernel, namespace))


def _rebind(function: Any, namespace: dict[str, Any]) -> Any:
    """A copy of ``function`` whose globals are ``namespace``."""
    copy = types.FunctionType(
        function.__code__, namespace, function.__name__, function.__defaults__, function.__closure__
    )
    copy.__qualname__ = f"{function.__qualname__}__{_CACHE_TAG}"
    copy.__module__ = function.__module__
    copy.__doc__ = function.__doc__
    return copy


__all__ = ["compile_kernel"]
