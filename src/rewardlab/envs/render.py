"""Text pictures of worlds: emoji grids for terminals and Gymnasium's ``ansi`` mode."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from rewardlab.envs.layout import DANGER, EMPTY, GOAL, SMALL_GOAL, START, WALL, Layout

if TYPE_CHECKING:
    from rewardlab.envs.lineworld import LineWorld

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


def draw_grid(
    layout: Layout,
    *,
    robot: int | None = None,
    policy: Sequence[int | None] | None = None,
    arrows: str = "↑→↓←",
) -> str:
    """The grid as lines of emoji; with ``policy``, normal cells show its arrows instead."""
    lines = []
    for row, line in enumerate(layout.rows):
        cells = []
        for col, char in enumerate(line):
            state = layout.state(row, col)
            if state == robot:
                cells.append(ROBOT)
            elif (
                policy is not None and char in (EMPTY, START, DANGER) and policy[state] is not None
            ):
                cells.append(arrows[policy[state]] + " ")  # type: ignore[index]
            else:
                cells.append(SYMBOLS[char])
        lines.append(" ".join(cells))
    return "\n".join(lines) + "\n"


def draw_line(world: LineWorld, *, robot: int | None = None) -> str:
    """The 1-D world as one row of emoji with the positions numbered underneath."""
    cells = []
    for position in range(world.n_states):
        if position == robot:
            cells.append(ROBOT)
        elif position == world.goal:
            cells.append(SYMBOLS[GOAL])
        elif position == world.danger:
            cells.append(SYMBOLS[DANGER])
        else:
            cells.append(SYMBOLS[EMPTY])
    numbers = " ".join(f"{p:<2}" for p in range(world.n_states))
    return " ".join(cells) + "\n" + numbers + "\n"
