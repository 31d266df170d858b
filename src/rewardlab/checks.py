"""Checks of numbers that users hand in, with the error messages the whole lab shares."""

from __future__ import annotations

import math
from numbers import Integral
from typing import Any

from rewardlab.errors import ConfigError


def finite(value: Any, name: str) -> float:
    """``value`` as a float, or a ConfigError naming ``name`` (no bools, NaN or infinity)."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"{name} must be a finite number, got {value!r}", field=name)
    return float(value)


def unit_interval(value: Any, name: str) -> float:
    """``value`` as a float in [0, 1] (γ, ε and their kin)."""
    number = finite(value, name)
    if not 0.0 <= number <= 1.0:
        raise ConfigError(f"{name} must be in [0, 1], got {value!r}", field=name)
    return number


def whole(
    value: Any, name: str, minimum: int, maximum: int | None = None, *, why: str = "", fix: str = ""
) -> int:
    """``value`` as an int in ``[minimum, maximum]``, or a ConfigError naming ``name``.

    NumPy integers count as whole numbers; booleans do not. ``why`` follows the bound in the
    message ("≥ 2 so the conclusion is not one lucky run"), ``fix`` follows the value.
    """
    if (
        isinstance(value, bool)
        or not isinstance(value, Integral)
        or int(value) < minimum
        or (maximum is not None and int(value) > maximum)
    ):
        bound = f"≥ {minimum}" if maximum is None else f"from {minimum} to {maximum}"
        raise ConfigError(
            f"{name} must be a whole number {bound}{why}, got {value!r}{fix}", field=name
        )
    return int(value)
