"""Strict JSON from results: NumPy values become Python ones, NaN and infinity become null."""

from __future__ import annotations

import math
from typing import Any


def jsonable(value: Any) -> Any:
    """``value`` with every NumPy array or scalar turned into Python numbers and lists,
    and every non-finite float into ``None``, so ``json.dumps(..., allow_nan=False)`` works."""
    if isinstance(value, dict):
        return {str(key): jsonable(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [jsonable(item) for item in value]
    if hasattr(value, "tolist"):
        return jsonable(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
