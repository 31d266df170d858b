"""Smoothing a learning curve: the moving average every picture of one draws."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rewardlab.errors import ConfigError

__all__ = ["late_count", "moving_average", "window_for"]


def window_for(episodes: int) -> int:
    """The smoothing window for a run of ``episodes``: about 25 averaged points across it.

    The page's chart (``chart.js``, ``windowFor``) uses the same rule.
    """
    return max(1, round(episodes / 25))


def late_count(episodes: int) -> int:
    """How many episodes make "the last tenth" of a run of ``episodes`` (at least one):
    where late success, late return and the settling of the values are measured."""
    return max(1, episodes // 10)


def moving_average(values: ArrayLike, window: int) -> NDArray[np.float64]:
    """Trailing mean over the last ``window`` values (fewer at the very start).

    Unlike ``np.convolve(..., "valid")`` the result is as long as the input, so it lines up
    with the episode numbers and the first episodes are not silently dropped.
    """
    if window < 1:
        raise ConfigError(f"window must be a whole number ≥ 1, got {window!r}", field="window")
    data = np.asarray(values, dtype=np.float64)
    sums = np.cumsum(np.insert(data, 0, 0.0, axis=-1), axis=-1)
    ends = np.arange(1, data.shape[-1] + 1)
    starts = np.maximum(0, ends - window)
    return np.asarray((sums[..., ends] - sums[..., starts]) / (ends - starts))
