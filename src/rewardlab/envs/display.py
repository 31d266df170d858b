"""How worlds and models look in a notebook: a one-line text form and an SVG picture.

Worlds call :func:`world_html` from their ``_repr_html_``; plans and training results
draw their models with :func:`model_picture`, adding values, best moves and a path.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from rewardlab.envs.actions import move_of
from rewardlab.envs.layout import DANGER, GOAL, START, WALL
from rewardlab.envs.mdp import TabularMDP
from rewardlab.envs.numbers import minus
from rewardlab.envs.rewards import Rewards
from rewardlab.envs.svg import figure, grid_svg


class Pictured(Protocol):
    """What a picture of a world reads: part of :class:`~rewardlab.envs.maps.World`.

    (The worlds call this module, so it cannot import their protocol without a cycle.)
    """

    @property
    def name(self) -> str: ...
    @property
    def shape(self) -> tuple[int, int]: ...
    @property
    def rewards(self) -> Rewards: ...
    @property
    def max_steps(self) -> int: ...
    def rows(self) -> tuple[str, ...]: ...
    def rules(self) -> dict[str, Any]: ...


DANGER_WORDS = {
    "continue": "danger costs its penalty and the robot carries on",
    "end": "danger ends the episode",
    "restart": "danger sends the robot back to the start",
}


def signed(value: float) -> str:
    return minus(f"{value:+g}")


def rules_line(world: Pictured) -> str:
    """The world's rewards and rules in one sentence."""
    table = world.rewards
    has_small_goal = any("g" in row for row in world.rows())
    rewards = [f"goal {signed(table.goal)}"]
    if has_small_goal:
        rewards.append(f"small goal {signed(table.small_goal)}")
    rewards += [f"move {signed(table.step)}", f"wall {signed(table.wall)}",
                f"danger {signed(table.danger)}"]
    rules = world.rules()
    parts = ["Rewards: " + ", ".join(rewards)]
    if "danger" in rules:
        parts.append(DANGER_WORDS[rules["danger"]])
    if rules.get("slip"):
        parts.append(f"moves slip sideways {rules['slip']:.0%} of the time")
    parts.append(f"at most {world.max_steps} moves")
    return "; ".join(parts) + "."


def world_repr(world: Pictured) -> str:
    """``<GridWorld 'chapter' 5×5: goal +10, move -1, wall -5, danger -10>``."""
    n_rows, n_cols = world.shape
    table = world.rewards
    return (
        f"<{type(world).__name__} {world.name!r} {n_rows}×{n_cols}: goal {table.goal:+g}, "
        f"move {table.step:+g}, wall {table.wall:+g}, danger {table.danger:+g}>"
    )


def world_html(world: Pictured) -> str:
    n_rows, n_cols = world.shape
    picture = grid_svg(world.rows(), label=f"the map {world.name}")
    return figure(
        picture,
        caption=f"{world.name}: {n_rows} × {n_cols}",
        notes=[rules_line(world), "🚪 start · 🏁 goal · ⭐ small goal · ⚠️ danger · 🧱 wall"],
    )


def model_rows(mdp: TabularMDP) -> tuple[str, ...] | None:
    """The model's map rows; for a grid model without them (Gymnasium's), plain cells with
    its start, walls, goals and other ends marked (FrozenLake's holes as danger); ``None``
    when its states are no grid (Taxi)."""
    if mdp.rows:
        return mdp.rows
    if mdp.shape is None:
        return None
    n_rows, n_cols = mdp.shape
    goals = np.zeros(mdp.n_states, dtype=bool)
    goals[mdp.next_state[mdp.goal & (mdp.prob > 0)]] = True
    cells = []
    for state in range(n_rows * n_cols):
        if mdp.blocked is not None and mdp.blocked[state]:
            cells.append(WALL)
        elif goals[state]:
            cells.append(GOAL)
        elif mdp.terminal_mask[state]:
            cells.append(DANGER)
        elif mdp.start[state] > 0:
            cells.append(START)
        else:
            cells.append(".")
    return tuple("".join(cells[r * n_cols : (r + 1) * n_cols]) for r in range(n_rows))


def model_deltas(mdp: TabularMDP) -> tuple[tuple[int, int], ...] | None:
    """Each action's (row, column) change; Gymnasium's grid envs name their actions, and
    the moves follow from the names (as their arrows do:
    :func:`~rewardlab.envs.actions.arrow_of`)."""
    if mdp.deltas:
        return mdp.deltas
    moves = [move_of(name) for name in mdp.action_names]
    if any(move is None for move in moves):  # (Action.UP is 0: test for None, not truth)
        return None
    return tuple(move.delta for move in moves if move is not None)


def model_picture(
    mdp: TabularMDP,
    *,
    values: Sequence[float],
    ties: Sequence[Sequence[int]],
    path: Sequence[int] | None,
    label: str,
) -> str | None:
    """The model's grid with values, best moves and a path; ``None`` when it is no grid."""
    rows = model_rows(mdp)
    if rows is None or len(rows) * len(rows[0]) != mdp.n_states:
        return None
    deltas = model_deltas(mdp)
    stands = standing_states(mdp)
    return grid_svg(
        rows,
        deltas=deltas or (),
        values=[float(v) if stands[s] else None for s, v in enumerate(values)],
        ties=[list(t) if stands[s] else [] for s, t in enumerate(ties)] if deltas else None,
        path=path,
        label=label,
    )


def standing_states(mdp: TabularMDP) -> Any:
    """Where the robot can stand and go on deciding, reached from the start: not a goal, nor
    a cliff that ends the episode or sends the robot back to the start. Nothing learned
    elsewhere means anything, so pictures draw no value or arrow there."""
    moves = (mdp.prob > 0) & ~mdp.terminated
    seen = mdp.start > 0
    frontier = seen.copy()
    while frontier.any():
        reached = np.zeros_like(seen)
        reached[mdp.next_state[frontier][moves[frontier]]] = True
        frontier = reached & ~seen
        seen |= reached
    return seen


def ties_of(mdp: TabularMDP, best: Any) -> list[list[int]]:
    """Every best action of each state where something is decided (an arrow each)."""
    decided = ~mdp.terminal_mask
    if mdp.blocked is not None:
        decided &= ~mdp.blocked
    return [
        [int(a) for a in range(mdp.n_actions) if best[state, a]] if decided[state] else []
        for state in range(mdp.n_states)
    ]
