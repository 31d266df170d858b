"""The bounds of every numeric request field, built once from :mod:`rewardlab.limits`.

The request schemas enforce them (:meth:`Bound.field`), the refusals put them in words
(:meth:`Bound.words`) and ``GET /api/meta`` serves them (:meth:`Bound.to_dict`), so the
page's ``min``/``max`` and range labels, the OpenAPI schema and the error messages cannot
disagree.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pydantic import Field

from rewardlab.limits import (
    MAX_EPISODES,
    MAX_SEED,
    MAX_STEPS_WEB,
    MAX_TEMPERATURE,
    MAX_TRACE,
    REWARD_BOUND,
    SLIP_BELOW,
    WEB_MAX_SIDE,
    WEB_MIN_SIDE,
)


def number(value: float) -> str:
    """A bound as people write it: ``1`` rather than ``1.0``, every digit of a large one."""
    return str(int(value)) if float(value).is_integer() else str(value)


@dataclass(frozen=True)
class Bound:
    """The values one field accepts: ``low`` to ``high``, either end possibly left out."""

    low: float
    high: float
    whole: bool = False
    """Whole numbers only."""
    low_exclusive: bool = False
    high_exclusive: bool = False
    unit: str = ""
    """What is counted, for the words: "a whole number of moves"."""

    def field(self) -> Any:
        """The pydantic constraints, to put in an ``Annotated`` type."""
        # A constraint given as None is no constraint.
        return Field(
            gt=self.low if self.low_exclusive else None,
            ge=None if self.low_exclusive else self.low,
            lt=self.high if self.high_exclusive else None,
            le=None if self.high_exclusive else self.high,
            allow_inf_nan=None if self.whole else False,
        )

    def words(self) -> str:
        """What the field accepts, in a sentence's words: "a number from 0 to 1"."""
        kind = "a whole number" if self.whole else "a number"
        if self.unit:
            kind += f" of {self.unit}"
        low, high = number(self.low), number(self.high)
        if self.low_exclusive:
            return f"{kind} greater than {low} and at most {high}"
        if self.high_exclusive:
            return f"{kind} from {low} up to, but not including, {high}"
        return f"{kind} from {low} to {high}"

    def to_dict(self) -> dict[str, Any]:
        return {
            "min": self.low,
            "max": self.high,
            "min_exclusive": self.low_exclusive,
            "max_exclusive": self.high_exclusive,
            "whole": self.whole,
            "words": self.words(),
        }


_UNIT = Bound(0.0, 1.0)
FIELDS: dict[str, Bound] = {
    "episodes": Bound(1, MAX_EPISODES, whole=True),
    "seed": Bound(0, MAX_SEED, whole=True),
    "trace": Bound(0, MAX_TRACE, whole=True),
    "max_steps": Bound(1, MAX_STEPS_WEB, whole=True, unit="moves"),
    "alpha": Bound(0.0, 1.0, low_exclusive=True),
    "gamma": _UNIT,
    "epsilon": _UNIT,
    "epsilon_min": _UNIT,
    "temperature": Bound(0.0, MAX_TEMPERATURE, low_exclusive=True),
    # At 1 a move would never go where it is aimed.
    "slip": Bound(0.0, SLIP_BELOW, high_exclusive=True),
    "reward": Bound(-REWARD_BOUND, REWARD_BOUND),
    # Not a body field of its own: the rows and the columns of designed map text.
    "side": Bound(WEB_MIN_SIDE, WEB_MAX_SIDE, whole=True),
}
"""Every bounded field by name; ``reward`` is each entry of a reward table."""
