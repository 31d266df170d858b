"""The moves of rewardlab's worlds and how each is drawn: the one home of the action arrows.

Grid moves are numbered the same in every rewardlab environment. The line world's two
moves and Gymnasium's named actions take their arrows and directions from :class:`Action`
(see :func:`arrow_of`), so nothing else restates them.
"""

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
    def delta(self) -> tuple[int, int]:
        """The (row, column) change this move asks for, as on a grid of one row."""
        return Action[self.name].delta

    @property
    def arrow(self) -> str:
        """A one-character arrow for drawing policies."""
        return Action[self.name].arrow


_DELTAS = {Action.UP: (-1, 0), Action.RIGHT: (0, 1), Action.DOWN: (1, 0), Action.LEFT: (0, -1)}
_COMPASS = {"north": Action.UP, "east": Action.RIGHT, "south": Action.DOWN, "west": Action.LEFT}
"""Taxi names its moves by the compass."""
ACTION_LETTERS = {"pickup": "P", "dropoff": "D"}
"""Taxi's two actions that are not moves, drawn as a letter where the others get an arrow."""


def move_of(name: str) -> Action | None:
    """The grid move an action called ``name`` is (``up``, ``north``…), if it is one."""
    key = name.lower()
    if key.upper() in Action.__members__:
        return Action[key.upper()]
    return _COMPASS.get(key)


def arrow_of(name: str) -> str | None:
    """How to draw the action called ``name`` (``up``, ``north``, ``pickup``…).

    Returns:
        A move's arrow, a letter for Taxi's pickup and drop-off, or ``None`` for a name
        the lab does not know how to draw.
    """
    move = move_of(name)
    return move.arrow if move is not None else ACTION_LETTERS.get(name.lower())


_TIED = {
    frozenset({Action.UP, Action.DOWN}): "↕",
    frozenset({Action.LEFT, Action.RIGHT}): "↔",
    frozenset({Action.UP, Action.RIGHT}): "↗",
    frozenset({Action.RIGHT, Action.DOWN}): "↘",
    frozenset({Action.DOWN, Action.LEFT}): "↙",
    frozenset({Action.LEFT, Action.UP}): "↖",
}
SEVERAL_TIED = "✛"
"""Drawn where three or more moves tie for best (or two that make no corner)."""


def tied_arrow(names: list[str]) -> str:
    """One glyph for the moves called ``names``, all tied for best: the move's arrow for one
    (a letter for Taxi's ``P`` and ``D``), ``↘`` for down and right, ``✛`` for more."""
    if len(names) == 1:
        return arrow_of(names[0]) or names[0][:1].upper()
    moves = frozenset(move_of(name) for name in names)
    return _TIED.get(moves, SEVERAL_TIED)  # type: ignore[arg-type]
