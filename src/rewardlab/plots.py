"""Matplotlib figures of learning and of worlds: curves, values, policies, Q triangles.

Every function returns a :class:`matplotlib.figure.Figure` built directly (never through
``pyplot``), so nothing touches global plotting state and no window ever opens. Save one
with ``fig.savefig("out.png")`` or ``"out.svg"``: the suffix picks the format. To look at
one interactively, hand it to a notebook cell or ``fig.show()`` with a GUI backend.

Grid figures draw cell ``(row, col)`` at x = col, y = row with row 0 at the top, exactly
as the terminal draws the map. Matplotlib's default fonts have no emoji, so cells are
labelled with the map letters instead: ``S`` start, ``G`` goal, ``g`` small goal,
``X`` danger; walls are dark grey.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.colors import Normalize, TwoSlopeNorm
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from numpy.typing import ArrayLike, NDArray

from rewardlab.agents.curves import moving_average
from rewardlab.envs.layout import DANGER, EMPTY, GOAL, SMALL_GOAL, WALL
from rewardlab.envs.maps import World
from rewardlab.envs.numbers import minus
from rewardlab.errors import ConfigError

VALUE_COLOURS = "RdYlGn"
"""Red for bad, green for good: the same reading as the terminal's value table."""
WALL_COLOUR = "#444444"


def _returns_of(result_or_returns: Any) -> NDArray[np.float64]:
    returns = getattr(result_or_returns, "returns", result_or_returns)
    values = np.asarray(returns, dtype=np.float64)
    if values.ndim != 1 or values.size == 0:
        raise ConfigError(
            f"a learning curve needs a non-empty list of episode returns, got shape {values.shape}",
            field="returns",
        )
    return values


def learning_curve(
    result_or_returns: Any, *, window: int = 20, title: str = "Learning curve"
) -> Figure:
    """Training return per episode (faint), its moving average (bold) and, for a run that
    measured it, the greedy policy's return as it learned (dashed, no exploration).

    The training return includes the random moves of exploring, so it alone can mislead:
    on ``two-goals`` a robot that never explores scores better than one that found the
    better goal; the greedy line shows what each has learned.

    Args:
        result_or_returns: a ``TrainResult`` (its ``returns`` and ``greedy`` curve are used)
            or a sequence of per-episode returns.
        window: episodes in the moving average.
        title: the figure's title.
    """
    returns = _returns_of(result_or_returns)
    episodes = np.arange(1, returns.size + 1)
    fig = Figure(figsize=(7, 4), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(
        episodes, returns, color="tab:blue", alpha=0.3, linewidth=1,
        label="training return per episode (exploring)",
    )
    ax.plot(
        episodes,
        moving_average(returns, window),
        color="tab:blue",
        linewidth=2.2,
        label=f"its moving average ({window} episodes)",
    )
    greedy = getattr(result_or_returns, "greedy", None)
    if greedy is not None:
        ax.plot(
            greedy.episodes, greedy.returns, color="tab:orange", linewidth=2, linestyle="--",
            marker=".", label="greedy policy's return (no exploring)",
        )
    ax.set_xlabel("episodes trained")
    ax.set_ylabel("total reward of an episode")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    return fig


def draw_band(
    ax: Axes, curves: ArrayLike, *, label: str, window: int = 1, colour: str | None = None
) -> None:
    """Draw the mean of ``curves`` (one row per seed) with a ±1 standard-deviation band."""
    data = np.asarray(curves, dtype=np.float64)
    if data.ndim != 2 or data.shape[1] == 0:
        raise ConfigError(
            f"curves must be a 2-D array (one row per seed), got shape {data.shape}",
            field="curves",
        )
    smooth = moving_average(data, window) if window > 1 else data
    mean = smooth.mean(axis=0)
    spread = smooth.std(axis=0)
    x = np.arange(1, data.shape[1] + 1)
    (line,) = ax.plot(x, mean, linewidth=2, color=colour, label=f"{label} ({data.shape[0]} seeds)")
    ax.fill_between(x, mean - spread, mean + spread, color=line.get_color(), alpha=0.2)


def curve_band(
    curves: ArrayLike | Mapping[str, ArrayLike],
    *,
    window: int = 1,
    title: str = "Mean over seeds (band: ±1 standard deviation)",
    xlabel: str = "episode",
    ylabel: str = "total reward of the episode",
) -> Figure:
    """Mean ± band of many runs: one 2-D array (seeds × episodes), or several by label."""
    groups = dict(curves) if isinstance(curves, Mapping) else {"mean": curves}
    fig = Figure(figsize=(7, 4), layout="constrained")
    ax = fig.add_subplot()
    for label, data in groups.items():
        draw_band(ax, data, label=label, window=window)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    return fig


def _kind(world: World, state: int) -> str | None:
    """The map letter worth drawing in a cell (None for plain cells)."""
    cell = world.cell(state)
    return None if cell == EMPTY else cell


def _directions(world: World) -> list[tuple[int, int]]:
    """(dx, dy) of each action in figure coordinates, where y grows downwards as rows do."""
    return [(d_col, d_row) for d_row, d_col in world.deltas]


def _check_length(world: World, values: Sequence[Any] | NDArray[Any], what: str) -> None:
    n_states = world.mdp().n_states
    if len(values) != n_states:
        raise ConfigError(
            f"{what} has {len(values)} entries but {world.name} has {n_states} states "
            "(one per cell, row by row)",
            field=what,
        )


def _grid_axes(world: World, title: str, *, colourbar_room: bool) -> tuple[Figure, Axes]:
    rows, cols = world.shape
    width = min(12.0, 1.1 * cols + (1.6 if colourbar_room else 0.6))
    height = min(12.0, 1.1 * rows + 0.9)
    fig = Figure(figsize=(width, height), layout="constrained")
    ax = fig.add_subplot()
    ax.set_xlim(-0.5, cols - 0.5)
    ax.set_ylim(rows - 0.5, -0.5)
    ax.set_aspect("equal")
    ax.set_xticks(range(cols))
    ax.set_yticks(range(rows))
    ax.set_xlabel("column")
    ax.set_ylabel("row")
    ax.set_title(title)
    return fig, ax


def _draw_cells(ax: Axes, world: World) -> None:
    """Walls as dark squares, danger hatched, and the S/G/g/X letters in a corner."""
    cols = world.shape[1]
    for state in range(world.mdp().n_states):
        row, col = divmod(state, cols)
        kind = _kind(world, state)
        fill = WALL_COLOUR if kind == WALL else "none"
        ax.add_patch(
            Rectangle(
                (col - 0.5, row - 0.5),
                1,
                1,
                facecolor=fill,
                edgecolor="#999999",
                lw=0.8,
                hatch="//" if kind == DANGER else None,
            )
        )
        if kind not in (None, WALL):
            ax.text(
                col - 0.42,
                row - 0.42,
                kind,
                ha="left",
                va="top",
                fontsize=9,
                fontweight="bold",
                color="black",
            )


def value_heatmap(world: World, v: ArrayLike, *, title: str = "State values V(s)") -> Figure:
    """One coloured square per cell with its value written in it.

    Walls and terminal cells (goals) are left uncoloured: nothing is decided there, and
    their value 0 would otherwise read as "neutral" in the middle of the scale.
    """
    values = np.asarray(v, dtype=np.float64)
    _check_length(world, values, "v")
    rows, cols = world.shape
    fig, ax = _grid_axes(world, title, colourbar_room=True)
    skip = world.mdp().terminal_mask
    shown = np.ma.masked_array(values, mask=skip).reshape(rows, cols)
    image = ax.imshow(shown, cmap=VALUE_COLOURS, norm=_value_norm(values[~skip]))
    fig.colorbar(image, ax=ax, shrink=0.8, label="value")
    _draw_cells(ax, world)
    for state, value in enumerate(values):
        if not skip[state]:
            row, col = divmod(state, cols)
            ax.text(col, row + 0.08, f"{value:.2f}", ha="center", va="center", fontsize=9)
    return fig


def _value_norm(values: NDArray[np.float64]) -> Normalize:
    """Centre the colour scale on zero when values have both signs, so 0 reads as neutral."""
    low, high = (float(values.min()), float(values.max())) if values.size else (0.0, 1.0)
    if low < 0 < high:
        return TwoSlopeNorm(vcenter=0.0, vmin=low, vmax=high)
    if low == high:
        return Normalize(vmin=low - 1, vmax=high + 1)
    return Normalize(vmin=low, vmax=high)


def policy_arrows(
    world: World,
    policy: Sequence[int | None] | NDArray[np.integer[Any]],
    *,
    title: str = "Greedy policy",
    path: Sequence[int] | None = None,
) -> Figure:
    """An arrow per cell for the action the policy takes; optionally a path drawn over it.

    ``policy`` holds one action per state, ``None`` (or −1) where nothing is decided
    (terminal and wall cells). ``path`` is a list of visited states, e.g. ``rollout.states``.
    """
    _check_length(world, policy, "policy")
    cols = world.shape[1]
    arrows = _directions(world)
    fig, ax = _grid_axes(world, title, colourbar_room=False)
    _draw_cells(ax, world)
    for state, action in enumerate(policy):
        if action is None or int(action) < 0 or _kind(world, state) in (WALL, GOAL, SMALL_GOAL):
            continue
        row, col = divmod(state, cols)
        dx, dy = arrows[int(action)]
        ax.annotate(
            "",
            xy=(col + 0.3 * dx, row + 0.3 * dy),
            xytext=(col - 0.3 * dx, row - 0.3 * dy),
            arrowprops={"arrowstyle": "-|>", "color": "tab:blue", "lw": 2},
        )
    if path is not None and len(path) > 1:
        xs = [s % cols for s in path]
        ys = [s // cols for s in path]
        # Under the arrows (zorder 1), so the path does not hide the policy it follows.
        ax.plot(
            xs,
            ys,
            color="tab:orange",
            linewidth=6,
            alpha=0.45,
            zorder=1,
            solid_capstyle="round",
            label="path from the start",
        )
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), frameon=False)
    return fig


def _triangles(row: int, col: int, n_actions: int) -> list[list[tuple[float, float]]]:
    """The pieces of cell (row, col), one per action, in action order."""
    x, y = float(col), float(row)
    left, right, top, bottom = x - 0.5, x + 0.5, y - 0.5, y + 0.5
    if n_actions == 2:
        return [
            [(left, top), (x, top), (x, bottom), (left, bottom)],
            [(x, top), (right, top), (right, bottom), (x, bottom)],
        ]
    centre = (x, y)
    return [
        [centre, (left, top), (right, top)],
        [centre, (right, top), (right, bottom)],
        [centre, (right, bottom), (left, bottom)],
        [centre, (left, bottom), (left, top)],
    ]


def q_triangles(world: World, q: ArrayLike, *, title: str | None = None) -> Figure:
    """Each cell cut into one triangle per action (up, right, down, left), coloured by Q.

    The best action's value is bold. The 1-D line world's two actions are the left and
    right halves of each cell.
    """
    table = np.asarray(q, dtype=np.float64)
    mdp = world.mdp()
    if table.shape != (mdp.n_states, mdp.n_actions):
        raise ConfigError(
            f"q must have shape ({mdp.n_states}, {mdp.n_actions}) for {world.name}, "
            f"got {table.shape}",
            field="q",
        )
    n_actions = mdp.n_actions
    cols = world.shape[1]
    if title is None:
        piece = "half" if n_actions == 2 else "triangle"
        title = f"Q-values: one {piece} per action, best in bold"
    fig, ax = _grid_axes(world, title, colourbar_room=True)
    skip = mdp.terminal_mask
    polygons, colours = [], []
    for state in range(mdp.n_states):
        if skip[state]:
            continue
        row, col = divmod(state, cols)
        polygons.extend(_triangles(row, col, n_actions))
        colours.extend(table[state])
    shown = np.asarray(colours)
    collection = PolyCollection(
        polygons,
        array=shown,
        cmap=VALUE_COLOURS,
        norm=_value_norm(shown),
        edgecolors="white",
        linewidths=0.6,
    )
    ax.add_collection(collection)
    fig.colorbar(collection, ax=ax, shrink=0.8, label="Q(s, a)")
    _draw_cells(ax, world)
    fontsize = 7 if cols <= 8 else 5
    # Each value sits in its action's piece: a triangle's middle, or a half's centre.
    reach = 0.25 if n_actions == 2 else 0.3
    offsets = [(reach * dx, reach * dy) for dx, dy in _directions(world)]
    for state in range(mdp.n_states):
        if skip[state]:
            continue
        row, col = divmod(state, cols)
        best = table[state].max()
        for action, (dx, dy) in enumerate(offsets):
            value = table[state, action]
            ax.text(
                col + dx,
                row + dy,
                f"{value:.1f}",
                ha="center",
                va="center",
                fontsize=fontsize,
                fontweight="bold" if value == best else "normal",
            )
    return fig


def reward_graph(
    rewards: Sequence[float] | NDArray[np.float64],
    *,
    labels: Sequence[str] | None = None,
    title: str = "Reward after each action",
) -> Figure:
    """One bar per action (green reward, red penalty) and the running total as a line.

    This is the chapter's "Interactive Reward Graph" (8.9) for a played or learned episode.
    ``labels`` names each step on the x axis (e.g. the action taken).
    """
    values = np.asarray(rewards, dtype=np.float64)
    if values.ndim != 1 or values.size == 0:
        raise ConfigError("a reward graph needs at least one reward", field="rewards")
    if labels is not None and len(labels) != values.size:
        raise ConfigError(
            f"labels has {len(labels)} entries but there are {values.size} rewards",
            field="labels",
        )
    steps = np.arange(1, values.size + 1)
    fig = Figure(figsize=(max(5.0, min(12.0, 0.45 * values.size + 2)), 4), layout="constrained")
    ax = fig.add_subplot()
    colours = ["tab:green" if r > 0 else "tab:red" if r < 0 else "tab:gray" for r in values]
    ax.bar(steps, values, color=colours, label="reward of the step")
    ax.plot(steps, np.cumsum(values), color="black", marker="o", markersize=3, label="total so far")
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_xticks(steps)
    if labels is not None:
        ax.set_xticklabels(list(labels), rotation=45, ha="right", fontsize=8)
    ax.set_xlabel("action")
    ax.set_ylabel("reward")
    # A true minus, as matplotlib writes its tick labels and the page its numbers.
    ax.set_title(f"{title} (total {minus(f'{values.sum():+g}')})")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(loc="best")
    return fig
