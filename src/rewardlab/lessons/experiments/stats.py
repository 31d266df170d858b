"""95 % intervals over seeds, and the words a conclusion says them in.

Every figure a conclusion leans on comes with the range the seeds allow for it:

- a yes/no outcome per seed (does the greedy walk reach the goal?): the Wilson score
  interval of the share;
- a number per seed (a return, a path length, a share of one run's episodes): Student's t
  interval of the mean;
- two settings compared: Newcombe's interval for the difference of two shares (his method
  10, built from the two Wilson intervals), or Welch's t interval for the difference of two
  means. When that interval contains 0 the seeds show no clear difference, and the
  conclusion says so.

Each seed is one independent run, so the seed (not the episode, whose outcomes within one
run depend on each other) is what is counted.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from scipy import stats

from rewardlab.envs.numbers import MINUS, percent

CONFIDENCE = 0.95
LEVEL = f"{CONFIDENCE:.0%} interval"
"""How a conclusion names its intervals the first time: "95% interval"."""


@dataclass(frozen=True)
class Interval:
    """An estimate over seeds with its 95 % interval."""

    mean: float
    """The share or mean over the seeds where the measure applies."""
    low: float
    high: float
    n: int
    """How many seeds it rests on (a seed whose measure is NaN does not count)."""
    method: str
    """``wilson`` (a share) or ``t`` (a mean)."""

    @property
    def share(self) -> bool:
        return self.method == "wilson"

    @property
    def exact(self) -> bool:
        """Every seed gave the same number: there is no range to give."""
        return self.n > 1 and self.low == self.high

    def to_dict(self) -> dict[str, Any]:
        return {
            "mean": self.mean,
            "low": self.low,
            "high": self.high,
            "n": self.n,
            "method": self.method,
        }


@dataclass(frozen=True)
class Difference:
    """``first − second`` with its 95 % interval."""

    first: Interval
    second: Interval
    mean: float
    low: float
    high: float
    method: str
    """``newcombe`` (two shares) or ``welch`` (two means)."""

    @property
    def clear(self) -> bool:
        """Whether the interval leaves out 0: the seeds tell the two settings apart."""
        return self.low > 0 or self.high < 0

    @property
    def share(self) -> bool:
        return self.method == "newcombe"

    @property
    def exact(self) -> bool:
        """Every seed of both settings gave the same number: there is no range to give."""
        return self.low == self.high

    def to_dict(self) -> dict[str, Any]:
        return {
            "mean": self.mean,
            "low": self.low,
            "high": self.high,
            "n": [self.first.n, self.second.n],
            "method": self.method,
            "clear": self.clear,
        }


def _applying(values: Sequence[float]) -> NDArray[np.float64]:
    """The values where the measure applies (NaN marks a seed where it does not)."""
    data = np.asarray(values, dtype=np.float64)
    return data[~np.isnan(data)]


def share_interval(outcomes: Sequence[float]) -> Interval:
    """The share of seeds with a yes (1) among yes/no (1/0) outcomes, with its Wilson score
    interval; NaN outcomes (where the question does not apply) are left out."""
    data = _applying(outcomes)
    n = int(data.size)
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, 0, "wilson")
    k = int(data.sum())
    ends = stats.binomtest(k, n).proportion_ci(confidence_level=CONFIDENCE, method="wilson")
    return Interval(k / n, float(ends.low), float(ends.high), n, "wilson")


def mean_interval(values: Sequence[float]) -> Interval:
    """The mean of per-seed numbers with its Student t interval; NaN values are left out.

    Every seed giving the same number makes the interval that number; one seed gives none.
    """
    data = _applying(values)
    n = int(data.size)
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, 0, "t")
    mean = float(data.mean())
    if n == 1:
        return Interval(mean, math.nan, math.nan, 1, "t")
    half = _t(n - 1) * float(data.std(ddof=1)) / math.sqrt(n)
    return Interval(mean, mean - half, mean + half, n, "t")


def share_difference(first: Interval, second: Interval) -> Difference:
    """Newcombe's hybrid score interval for the difference of two shares (method 10)."""
    p1, p2 = first.mean, second.mean
    below = math.hypot(p1 - first.low, second.high - p2)
    above = math.hypot(first.high - p1, p2 - second.low)
    d = p1 - p2
    return Difference(first, second, d, d - below, d + above, "newcombe")


def mean_difference(first: Sequence[float], second: Sequence[float]) -> Difference:
    """Welch's t interval for the difference of two means (unequal variances)."""
    a, b = _applying(first), _applying(second)
    one, two = mean_interval(a.tolist()), mean_interval(b.tolist())
    d = one.mean - two.mean
    if a.size < 2 or b.size < 2:
        return Difference(one, two, d, math.nan, math.nan, "welch")
    v1, v2 = float(a.var(ddof=1)) / a.size, float(b.var(ddof=1)) / b.size
    if v1 + v2 == 0:
        # Every seed of both settings gave the same number: the difference is exact.
        return Difference(one, two, d, d, d, "welch")
    df = (v1 + v2) ** 2 / (v1**2 / (a.size - 1) + v2**2 / (b.size - 1))
    half = _t(df) * math.sqrt(v1 + v2)
    return Difference(one, two, d, d - half, d + half, "welch")


def _t(df: float) -> float:
    """The two-sided critical value of Student's t for :data:`CONFIDENCE`."""
    return float(stats.t.ppf(0.5 + CONFIDENCE / 2, df))


Style = Literal["share", "number", "signed"]
"""How a figure is written: ``share`` as a percentage (a difference of two in percentage
points), ``number`` with fixed decimals (``8.50``), ``signed`` with its sign (a return,
``+70.41``). Every minus is a true minus sign."""


def _style(figure: Interval | Difference, style: Style | None) -> Style:
    return style or ("share" if figure.share else "number")


def estimate(interval: Interval, *, style: Style | None = None, digits: int = 2) -> str:
    """The estimate alone: ``45%``, ``8.50`` or ``−29.49``."""
    style = _style(interval, style)
    if style == "share":
        return percent(interval.mean)
    return _signed(interval.mean, digits) if style == "signed" else _fixed(interval.mean, digits)


def said(
    interval: Interval,
    *,
    style: Style | None = None,
    digits: int = 2,
    after: str = "",
    named: bool = True,
) -> str:
    """The estimate and its interval in words: ``45% of 20 seeds (95% interval 26–66%)``
    (``after`` is `` of 20 seeds``), ``−29.49 (95% interval −30.27 to −28.71)``.
    ``named=False`` leaves out "95% interval" (for every figure after the first). Where
    every seed gave the same number, that is said instead of a range."""
    if interval.n == 0:
        return f"nothing{after} (no seed to measure)"
    style = _style(interval, style)
    text = f"{estimate(interval, style=style, digits=digits)}{after}"
    if math.isnan(interval.low):
        return f"{text} (one seed: no interval)"
    if interval.exact:
        return f"{text} (every seed)"
    label = f"{LEVEL} " if named else ""
    return f"{text} ({label}{_range(interval.low, interval.high, style, digits)})"


def difference_said(
    difference: Difference,
    *,
    style: Style | None = None,
    digits: int = 2,
    more: str = "more",
    less: str = "less",
    named: bool = True,
) -> str:
    """A difference in words: ``0.50 more (95% interval 0.08–0.92)``, ``55 points less
    (95% interval 31–72)`` (percentage points, for shares), or ``no clear difference
    (95% interval −0.20 to +0.40)`` when the interval contains 0."""
    style = _style(difference, style)
    low, high = difference.low, difference.high
    if math.isnan(low):
        return "no clear difference (too few seeds to tell)"
    label = f"{LEVEL} " if named else ""
    scale, places, unit = (100.0, 0, " points") if style == "share" else (1.0, digits, "")
    if not difference.clear:
        if difference.exact:
            return "no clear difference (every seed of both gave the same)"
        ends = f"{_signed(scale * low, places)} to {_signed(scale * high, places)}{unit}"
        return f"no clear difference ({label}{ends})"
    size, word = (difference.mean, more) if difference.mean > 0 else (-difference.mean, less)
    if difference.mean < 0:
        low, high = -high, -low
    ends = _range(scale * low, scale * high, "number", places)
    return f"{_fixed(scale * size, places)}{unit} {word} ({label}{ends})"


def _fixed(value: float, digits: int) -> str:
    """``value`` with ``digits`` decimals and a true minus, unsigned where it shows as 0."""
    text = f"{abs(value):.{digits}f}"
    return f"{MINUS}{text}" if value < 0 and float(text) != 0 else text


def _signed(value: float, digits: int) -> str:
    """``+0.40``, ``−16``; no sign on what shows as zero (``0``, ``0.00``)."""
    text = _fixed(value, digits)
    return text if text.startswith(MINUS) or float(text) == 0 else f"+{text}"


def _range(low: float, high: float, style: Style, digits: int) -> str:
    """``26–66%``, ``8.08–8.92``, or ``−30.27 to −28.71`` once a sign is involved. A share
    is shown within 0–100 % even where a t interval of per-seed shares runs past it."""
    if style == "share":
        return f"{round(100 * max(0.0, low))}–{round(100 * min(1.0, high))}%"
    if style == "signed":
        return f"{_signed(low, digits)} to {_signed(high, digits)}"
    ends = _fixed(low, digits), _fixed(high, digits)
    return f"{ends[0]} to {ends[1]}" if low < 0 or high < 0 else f"{ends[0]}–{ends[1]}"
