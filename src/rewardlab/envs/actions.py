"""The four moves of the grid world, numbered the same in every rewardlab environment."""

from __future__ import annotations

from enum import IntEnum


class Action(IntEnum):
    """Grid moves: ``0=UP, 1=RIGHT, 2=DOWN, 3=LEFT`` (clockwise from up)."""

    UP = 0
    RIGHT = 1
    DOWN = 2
    LEFT = 3

    @property
    def delta(self) -> tuple[int, int]:
        """The (row, column) change this move asks for."""
        return _DELTAS[self]

    @property
    def arrow(self) -> str:
        """A one-character arrow for drawing policies."""
        return "↑→↓←"[self]

    @property
    def perpendicular(self) -> tuple[Action, Action]:
        """The two moves at right angles, where a slipping robot may end up."""
        return Action((self + 1) % 4), Action((self + 3) % 4)


class LineAction(IntEnum):
    """Moves of the 1-D line world, numbered as in the chapter's code: ``0=LEFT, 1=RIGHT``."""

    LEFT = 0
    RIGHT = 1

    @property
    def arrow(self) -> str:
        """A one-character arrow for drawing policies."""
        return "←→"[self]


_DELTAS = {Action.UP: (-1, 0), Action.RIGHT: (0, 1), Action.DOWN: (1, 0), Action.LEFT: (0, -1)}
