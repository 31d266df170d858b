"""Text pictures of worlds: emoji grids for terminals and Gymnasium's ``ansi`` mode.

The functions here take plain data (rows of map characters, arrows) and know no world
type: each world calls them from its ``draw``, so this module imports none of them.
"""

from __future__ import annotations

from collections.abc import Sequence

from rewardlab.envs.layout import DANGER, EMPTY, GOAL, SMALL_GOAL, START, WALL

ROBOT = "🤖"
SYMBOLS = {
    START: "🚪",
    GOAL: "🏁",
    SMALL_GOAL: "⭐",
    DANGER: "⚠️",
    WALL: "🧱",
    EMPTY: "⬜",
}
"""One emoji per kind of cell; every one is two columns wide in an emoji-capable terminal."""

LEGEND = "🤖 robot  🚪 start  🏁 goal  ⭐ small goal  ⚠️ danger  🧱 wall  ⬜ normal"

_ACTED_IN = (EMPTY, START, DANGER)
"""Cells where a policy's arrow replaces the cell's emoji."""


def draw_grid(
    rows: Sequence[str],
    *,
    robot: int | None = None,
    policy: Sequence[int | None] | None = None,
    arrows: Sequence[str] = (),
) -> str:
    """The grid as lines of emoji; with ``policy``, normal cells show its arrows instead.

    Args:
        rows: one string of map characters per row (``S G g X # .``).
        robot: the state (``row * n_cols + col``) to draw the robot on.
        policy: one action (or ``None``) per state.
        arrows: one string per action, needed with ``policy``.
    """
    n_cols = len(rows[0]) if rows else 0
    lines = []
    for row, line in enumerate(rows):
        cells = []
        for col, char in enumerate(line):
            state = row * n_cols + col
            action = policy[state] if policy is not None else None
            if state == robot:
                cells.append(ROBOT)
            elif action is not None and char in _ACTED_IN:
                cells.append(arrows[action] + " ")
            else:
                cells.append(SYMBOLS[char])
        lines.append(" ".join(cells))
    return "\n".join(lines) + "\n"


def draw_line(
    cells: str,
    *,
    robot: int | None = None,
    policy: Sequence[int | None] | None = None,
    arrows: Sequence[str] = (),
) -> str:
    """A one-row world as emoji with the positions numbered underneath (see :func:`draw_grid`)."""
    numbers = " ".join(f"{p:<2}" for p in range(len(cells)))
    return draw_grid([cells], robot=robot, policy=policy, arrows=arrows) + numbers + "\n"
