"""Large generated mazes, for speed measurements and for learners who want a harder grid.

A maze is a grid whose open cells form a tree: rooms sit on even rows and columns, and
a randomised depth-first search knocks down the wall between a room and a fresh
neighbour until every room is joined, so there is exactly one way between any two
cells. The start is the top-left room, the goal the bottom-right one.
"""

from __future__ import annotations

import numpy as np

from rewardlab.checks import whole
from rewardlab.envs.gridworld import GridWorld
from rewardlab.envs.layout import EMPTY, GOAL, START, WALL, Layout
from rewardlab.limits import LIBRARY_MAX_SIDE

_STEPS = ((-1, 0), (0, 1), (1, 0), (0, -1))


def generate_maze(
    rows: int, cols: int, *, seed: int = 0, max_steps: int | None = None
) -> GridWorld:
    """A random perfect maze of ``rows`` × ``cols`` cells as a :class:`GridWorld`.

    Args:
        rows, cols: grid size, 3 to the library's largest side; an even size leaves the
            last row or column as wall.
        seed: the same seed gives the same maze.
        max_steps: the episode step cap; defaults to ``rows * cols`` (a long corridor
            can need that many moves).

    Returns:
        The maze with the default rewards, ready for ``.mdp()``, training and planning.

    Raises:
        ConfigError: a size or seed out of range.
    """
    for name, size in (("rows", rows), ("cols", cols)):
        whole(size, name, 3, LIBRARY_MAX_SIDE)
    whole(seed, "seed", 0)
    rng = np.random.default_rng(np.random.SeedSequence(seed))
    room_rows, room_cols = (rows + 1) // 2, (cols + 1) // 2
    grid = np.full((rows, cols), ord(WALL), dtype=np.uint8)
    grid[::2, ::2] = ord(EMPTY)
    visited = np.zeros((room_rows, room_cols), dtype=bool)
    visited[0, 0] = True
    stack = [(0, 0)]
    # One random number per visit picks where the search tries first; the other three
    # directions follow in turn, which keeps the search cheap in CPython at 10^6 cells.
    turns = rng.integers(0, 4, size=2 * room_rows * room_cols).tolist()
    turn = 0
    while stack:
        r, c = stack[-1]
        first = turns[turn]
        turn += 1
        for i in range(4):
            d_row, d_col = _STEPS[(first + i) % 4]
            nr, nc = r + d_row, c + d_col
            if 0 <= nr < room_rows and 0 <= nc < room_cols and not visited[nr, nc]:
                visited[nr, nc] = True
                grid[2 * r + d_row, 2 * c + d_col] = ord(EMPTY)
                stack.append((nr, nc))
                break
        else:
            stack.pop()
    grid[0, 0] = ord(START)
    grid[2 * (room_rows - 1), 2 * (room_cols - 1)] = ord(GOAL)
    layout = Layout(tuple(line.tobytes().decode("ascii") for line in grid))
    return GridWorld(
        layout=layout, max_steps=max_steps or rows * cols, name=f"maze-{rows}x{cols}-{seed}"
    )


__all__ = ["generate_maze"]
