"""The reward table of chapter 8.5 and the settings that decide what danger does."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from enum import StrEnum
from typing import Any

from rewardlab.errors import ConfigError


class DangerMode(StrEnum):
    """What happens after the robot steps into a danger cell."""

    CONTINUE = "continue"
    """The robot carries on from the danger cell (the chapter's 8.10 code walks through)."""
    END = "end"
    """The episode ends there."""
    RESTART = "restart"
    """The robot is sent back to the start (Sutton & Barto's cliff walk)."""


class Shaping(StrEnum):
    """Optional extra reward for moving closer to the goal (chapter 8.4)."""

    NONE = "none"
    CLOSER = "closer"
    """Naive: ``+closer`` whenever a move shortens the distance to the nearest goal."""
    POTENTIAL = "potential"
    """Potential-based (Ng et al. 1999): ``γ·Φ(s') − Φ(s)`` with ``Φ = −closer × distance``."""


@dataclass(frozen=True, kw_only=True)
class Rewards:
    """What the environment pays for each kind of move (chapter 8.5), all editable."""

    goal: float = 10.0
    """Reaching a goal cell (the episode ends)."""
    step: float = -1.0
    """Moving to a normal cell: a small cost that favours short paths."""
    wall: float = -5.0
    """Bumping into a wall or the edge; the robot stays where it is."""
    danger: float = -10.0
    """Entering a danger cell."""
    small_goal: float = 2.0
    """Reaching a small goal cell (``g`` in map text), for maps with two goals of unequal value."""
    closer: float = 1.0
    """Size of the shaping bonus for moving closer to the goal (used only with shaping)."""

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ConfigError(f"reward {name!r} must be a number, got {value!r}", field=name)
            if not math.isfinite(value):
                raise ConfigError(
                    f"reward {name!r} must be a finite number, got {value!r}", field=name
                )

    def as_dict(self) -> dict[str, float]:
        """The table as plain numbers, for JSON."""
        return {name: float(value) for name, value in asdict(self).items()}

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> Rewards:
        """Build a table from a mapping, naming any key that is not a reward."""
        allowed = set(cls.__dataclass_fields__)
        unknown = sorted(set(values) - allowed)
        if unknown:
            raise ConfigError(
                f"unknown reward {unknown[0]!r}; the rewards are {', '.join(sorted(allowed))}",
                field=unknown[0],
            )
        return cls(**values)


def parse_choice(enum: type[DangerMode] | type[Shaping], value: object, field: str) -> Any:
    """Turn a string (or enum member) into ``enum``, with an error that lists the choices."""
    if isinstance(value, enum):
        return value
    try:
        return enum(str(value))
    except ValueError:
        choices = ", ".join(member.value for member in enum)
        raise ConfigError(f"{field} must be one of {choices}; got {value!r}", field=field) from None
