"""Map text → :class:`Layout`: the grid's cells, parsed and checked against the rules.

Map text has one line per row. ``S`` start, ``G`` goal, ``g`` small goal, ``X`` danger,
``#`` wall, ``.`` normal cell; spaces between cells are ignored, so ``S . . G`` and
``S..G`` are the same row. There is one ``S`` and at least one goal, every row has the
same number of cells, and a goal can be reached from the start without crossing walls.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property

from rewardlab.errors import LayoutError
from rewardlab.limits import LIBRARY_MAX_SIDE

START, GOAL, SMALL_GOAL, DANGER, WALL, EMPTY = "S", "G", "g", "X", "#", "."
CELL_MEANINGS = {
    START: "start",
    GOAL: "goal",
    SMALL_GOAL: "small goal",
    DANGER: "danger",
    WALL: "wall",
    EMPTY: "normal cell",
}
_ALLOWED = ", ".join(f"{char} {meaning}" for char, meaning in CELL_MEANINGS.items())


@dataclass(frozen=True)
class Layout:
    """A rectangular grid of cells, validated. Cell ``(row, col)`` is state ``row*n_cols+col``."""

    rows: tuple[str, ...]
    """One string per row, one character per cell, no spaces."""

    @property
    def n_rows(self) -> int:
        return len(self.rows)

    @property
    def n_cols(self) -> int:
        return len(self.rows[0])

    @property
    def n_states(self) -> int:
        return self.n_rows * self.n_cols

    def cell(self, state: int) -> str:
        """The character of the cell that is ``state``."""
        row, col = divmod(state, self.n_cols)
        return self.rows[row][col]

    def state(self, row: int, col: int) -> int:
        return row * self.n_cols + col

    def cells(self) -> Iterator[tuple[int, int, str]]:
        """Every ``(row, col, char)``, row by row."""
        for row, line in enumerate(self.rows):
            for col, char in enumerate(line):
                yield row, col, char

    @cached_property
    def start(self) -> int:
        return next(self.state(r, c) for r, c, ch in self.cells() if ch == START)

    @cached_property
    def goals(self) -> tuple[int, ...]:
        return tuple(self.state(r, c) for r, c, ch in self.cells() if ch in (GOAL, SMALL_GOAL))

    def to_text(self) -> str:
        """Map text with a space between cells, one line per row."""
        return "\n".join(" ".join(line) for line in self.rows) + "\n"

    def neighbour(self, state: int, delta: tuple[int, int]) -> int | None:
        """The state one move away, or ``None`` when that is off the grid or a wall."""
        row, col = divmod(state, self.n_cols)
        r, c = row + delta[0], col + delta[1]
        if not (0 <= r < self.n_rows and 0 <= c < self.n_cols) or self.rows[r][c] == WALL:
            return None
        return self.state(r, c)

    @cached_property
    def goal_distance(self) -> tuple[int | None, ...]:
        """Fewest moves from each cell to the nearest goal around walls (``None``: no way)."""
        distance: list[int | None] = [None] * self.n_states
        queue = deque(self.goals)
        for goal in self.goals:
            distance[goal] = 0
        deltas = ((-1, 0), (0, 1), (1, 0), (0, -1))
        while queue:
            state = queue.popleft()
            for delta in deltas:
                nxt = self.neighbour(state, delta)
                if nxt is not None and distance[nxt] is None:
                    distance[nxt] = distance[state] + 1  # type: ignore[operator]
                    queue.append(nxt)
        return tuple(distance)


def parse_layout(text: str, *, max_side: int = LIBRARY_MAX_SIDE, min_side: int = 1) -> Layout:
    """Parse and validate map text.

    Args:
        text: the map, one line per row (see the module docstring for the cells).
        max_side: largest number of rows or columns allowed.
        min_side: smallest number of rows or columns allowed.

    Returns:
        The validated :class:`Layout`.

    Raises:
        LayoutError: naming the row and column of the problem, what was found and the fix.
    """
    lines = [line for line in text.splitlines() if line.strip()]
    if not lines:
        raise LayoutError("the map is empty; write one line per row, e.g. 'S . . G'")
    rows: list[str] = []
    for row_number, line in enumerate(lines, start=1):
        cells = "".join(line.split())
        for col_number, char in enumerate(cells, start=1):
            if char not in CELL_MEANINGS:
                raise LayoutError(
                    f"row {row_number}, column {col_number}: found {char!r}; "
                    f"the allowed cells are {_ALLOWED}"
                )
        rows.append(cells)
    width = len(rows[0])
    for row_number, cells in enumerate(rows, start=1):
        if len(cells) != width:
            raise LayoutError(
                f"row {row_number} has {len(cells)} cells but row 1 has {width}; "
                "every row needs the same number of cells"
            )
    for side, size in (("rows", len(rows)), ("columns", width)):
        if not min_side <= size <= max_side:
            one = side[:-1] if size == 1 else side
            fix = "add" if size < min_side else "remove"
            how = (
                "one line of text per row" if side == "rows" else "one symbol per cell in every row"
            )
            raise LayoutError(
                f"the map has {size} {one}, but a map needs {min_side} to {max_side} {side}: "
                f"{fix} some ({how})"
            )
    starts = [
        (r, c) for r, line in enumerate(rows, 1) for c, ch in enumerate(line, 1) if ch == START
    ]
    if not starts:
        raise LayoutError("the map has no start; mark exactly one cell with 'S'")
    if len(starts) > 1:
        where = "; ".join(f"row {r}, column {c}" for r, c in starts)
        raise LayoutError(f"the map has {len(starts)} starts ({where}); keep exactly one 'S'")
    layout = Layout(tuple(rows))
    if not layout.goals:
        raise LayoutError("the map has no goal; mark at least one cell with 'G'")
    if layout.goal_distance[layout.start] is None:
        row, col = starts[0]
        raise LayoutError(
            f"no goal can be reached from the start at row {row}, column {col}: "
            "walls ('#') close it in; open a way through"
        )
    return layout
