"""The numba fast path: the same kernels as :mod:`rewardlab.agents.kernel`, compiled.

Importing this package does not import numba; the kernels compile on first use.
"""

from __future__ import annotations

import importlib.util
from functools import cache
from typing import Any


def numba_available() -> bool:
    """Whether the numba backend can run here (numba installed and JIT not disabled)."""
    return importlib.util.find_spec("numba") is not None


@cache
def numba_td_kernel() -> Any:
    """The TD kernel compiled by numba (``NUMBA_DISABLE_JIT=1`` runs its Python source)."""
    from rewardlab.fast.compile import compile_kernel

    return compile_kernel()


__all__ = ["numba_available", "numba_td_kernel"]
