"""Rich renderings of grid values and policies for the terminal."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.actions import tied_arrow
from rewardlab.envs.layout import DANGER, GOAL, SMALL_GOAL, WALL
from rewardlab.envs.maps import World
from rewardlab.envs.render import SYMBOLS


def value_table(
    world: World, v: NDArray[np.float64], best: Sequence[Sequence[int]], title: str
) -> Any:
    """A rich Table with one cell per grid cell: the value and an arrow for every best move
    (several where moves tie)."""
    from rich.table import Table

    rows, cols = world.shape
    table = Table(title=title, show_header=False, show_lines=True, padding=(0, 1))
    for _ in range(cols):
        table.add_column(justify="center", min_width=7)
    arrows = world.arrows
    scale = max(1e-9, float(np.max(np.abs(v))))
    for r in range(rows):
        cells = []
        for c in range(cols):
            state = r * cols + c
            cell = world.cell(state)
            if cell in (WALL, GOAL, SMALL_GOAL):
                cells.append(SYMBOLS[cell])
                continue
            arrow = "".join(arrows[action] for action in best[state]) or " "
            colour = "green" if v[state] > 0 else "red" if v[state] < 0 else "white"
            weight = "bold " if abs(v[state]) > 0.5 * scale else ""
            mark = "⚠️ " if cell == DANGER else ""
            cells.append(f"{mark}[{weight}{colour}]{v[state]:.2f}[/]\n{arrow}")
        table.add_row(*cells)
    return table


def q_table(mdp: Any, q: NDArray[np.float64], *, limit: int = 40) -> Any:
    """The Q-table of any MDP as a rich Table (decision states only, at most ``limit`` rows).

    Cells are named as people read them, ``row`` and ``column`` counted from 1 (a line's
    positions as the chapter numbers them); only a model whose states are no grid (Taxi)
    shows its state numbers.
    """
    from rich.table import Table

    table = Table(title="Q-table (best action in bold)")
    if mdp.line:
        table.add_column("position", justify="right")
    elif mdp.shape is not None:
        table.add_column("row", justify="right")
        table.add_column("column", justify="right")
    else:
        table.add_column("state", justify="right")
    for name in mdp.action_names:
        table.add_column(name, justify="right")
    states = [s for s in range(mdp.n_states) if not mdp.terminal_mask[s]]
    for state in states[:limit]:
        best = q[state].max()
        values = [f"[bold]{x:.3f}[/]" if x == best else f"{x:.3f}" for x in q[state]]
        if mdp.shape is not None and not mdp.line:
            cell = [str(state // mdp.shape[1] + 1), str(state % mdp.shape[1] + 1)]
        else:
            cell = [str(state)]
        table.add_row(*cell, *values)
    if len(states) > limit:
        table.caption = f"{len(states) - limit} more states: use --json or --export for all"
    return table


def policy_grid(mdp: Any, best: Sequence[Sequence[int]]) -> str:
    """Arrows on the grid, one glyph per cell for all its best moves (``↘``: down and right
    tie; ``✛``: three or more), ``■`` where nothing is decided; empty when states are not
    cells or the actions have no drawing (see :attr:`TabularMDP.arrows`)."""
    arrows = mdp.arrows
    if mdp.shape is None or arrows is None:
        return ""
    rows, cols = mdp.shape
    lines = []
    for r in range(rows):
        cells = []
        for c in range(cols):
            actions = best[r * cols + c]
            cells.append(tied_arrow([mdp.action_names[a] for a in actions]) if actions else "■")
        lines.append(" ".join(cells))
    return "\n".join(lines)
