"""Built-in maps, :func:`load_map`, and the :class:`World` protocol every map answers.

Callers never ask a world what class it is; they ask it (a world is a
:class:`~rewardlab.envs.gridworld.GridWorld` or the chapter's
:class:`~rewardlab.envs.lineworld.LineWorld`, which answers as a map of one row):

- ``world.rows()`` / ``world.cell(state)``: the map's characters ``S G g X # .``;
- ``world.draw(robot=..., policy=...)`` / ``world.render(state)``: emoji text;
- ``world.arrows`` / ``world.deltas``: each action's arrow and (row, column) change;
- ``world.rules()`` / ``world.with_rules(...)``: the :data:`~rewardlab.envs.rules.RULES`
  it has (danger mode and slip on grids; none on the line), and a copy with some changed
  that refuses, by name, a rule the world lacks;
- ``world.spec()`` / :func:`world_from_spec`: plain JSON that rebuilds the world.

A Gymnasium model (:class:`~rewardlab.envs.mdp.TabularMDP`) draws its actions too:
``mdp.arrows`` comes from its action names (Taxi's pickup and drop-off get a letter).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, Self

from rewardlab.envs.gridworld import GridWorld
from rewardlab.envs.layout import parse_layout
from rewardlab.envs.lineworld import LineWorld
from rewardlab.envs.mdp import TabularMDP
from rewardlab.envs.rewards import DangerMode, Rewards
from rewardlab.envs.rules import refuse_unknown
from rewardlab.errors import ConfigError, LayoutError, MapNotFoundError


class World(Protocol):
    """What every world :func:`load_map` returns answers (see the module docstring)."""

    @property
    def name(self) -> str:
        """The map's name (``custom`` or ``design`` when it is not built in)."""

    @property
    def shape(self) -> tuple[int, int]:
        """``(n_rows, n_cols)``; the line is one row."""

    @property
    def n_states(self) -> int:
        """One state per cell, row by row."""

    @property
    def n_actions(self) -> int:
        """Four moves on a grid, two on the line."""

    @property
    def start_state(self) -> int:
        """Where every episode starts."""

    @property
    def rewards(self) -> Rewards:
        """What each kind of move pays."""

    @property
    def max_steps(self) -> int:
        """Time limit: episodes are truncated after this many steps."""

    @property
    def arrows(self) -> tuple[str, ...]:
        """One arrow per action, in action order."""

    @property
    def deltas(self) -> tuple[tuple[int, int], ...]:
        """The (row, column) change each action asks for, in action order."""

    def rows(self) -> tuple[str, ...]:
        """The map's cell characters, one string per row (state = row × n_cols + col)."""

    def cell(self, state: int) -> str:
        """The map character of ``state``."""

    def mdp(self) -> TabularMDP:
        """The model planners and learners read."""

    def draw(self, *, robot: int | None = None, policy: Sequence[int | None] | None = None) -> str:
        """Emoji text of the map with the robot at ``robot`` and ``policy``'s arrows."""

    def render(self, state: int | None = None) -> str:
        """Emoji text with the robot at ``state`` (the start by default)."""

    def _repr_html_(self) -> str:
        """The map as an SVG picture with its rules (a notebook cell's value draws this)."""

    def rules(self) -> dict[str, Any]:
        """The rules this world has and their values, as JSON (``{}`` for the line)."""

    def with_rules(self, **rules: Any) -> Self:
        """A copy with some rules changed; ``None`` keeps one; a rule it lacks is refused."""

    def replace(self, **changes: Any) -> Self:
        """A copy with some settings changed (``rewards``, ``max_steps``…)."""

    def spec(self) -> dict[str, Any]:
        """Plain JSON that :func:`world_from_spec` rebuilds this world from."""


WORLD_KINDS = {kind.KIND: kind for kind in (GridWorld, LineWorld)}
"""Each ``kind`` a world's spec names, and the class that rebuilds it."""


def world_from_spec(spec: Mapping[str, Any]) -> World:
    """The world that ``spec`` (from :meth:`World.spec`, e.g. in a run file) describes.

    Raises:
        ConfigError: an unknown ``kind``, or a setting that kind of world does not have.
    """
    kind = spec.get("kind") if isinstance(spec, Mapping) else None
    if kind not in WORLD_KINDS:
        raise ConfigError(
            f"unknown world kind {kind!r}; a world spec's kind is {' or '.join(WORLD_KINDS)}",
            field="kind",
        )
    world: World = WORLD_KINDS[kind].from_spec(spec)
    return world


@dataclass(frozen=True)
class BuiltinMap:
    """A named map with the settings it is meant to be played with."""

    name: str
    text: str
    summary: str
    """What the map is and what it teaches, in one sentence."""
    settings: dict[str, Any] = field(default_factory=dict)


BUILTIN_MAPS: dict[str, BuiltinMap] = {
    m.name: m
    for m in (
        BuiltinMap(
            "chapter",
            """
            S . . . .
            . . X . .
            . X . . .
            . . . X .
            . . . . G
            """,
            "The chapter's 5 × 5 robot world: start in a corner, goal in the far corner, "
            "three danger cells.",
        ),
        BuiltinMap(
            "classroom",
            """
            S . . . . . . .
            . # # . # # . .
            . . . . . . X .
            . # # . # # . .
            . . X . . . . .
            . # # . # # . G
            """,
            "Activity 1: from the door (start) to the charging station (goal) between rows "
            "of desks (walls), avoiding the wet floor (danger).",
        ),
        BuiltinMap(
            "cliff",
            """
            . . . . . . . . . . . .
            . . . . . . . . . . . .
            . . . . . . . . . . . .
            S X X X X X X X X X X G
            """,
            "Sutton & Barto's cliff walk (Example 6.6): −1 a move, −100 and back to the start "
            "for stepping off the cliff.",
            {
                "rewards": Rewards(goal=-1.0, step=-1.0, wall=-1.0, danger=-100.0),
                "danger": DangerMode.RESTART,
                "max_steps": 1000,
            },
        ),
        BuiltinMap(
            "detour",
            """
            S . . . .
            . . . . .
            X X X X .
            . . . . .
            G . . . .
            """,
            "A short way through danger or a long way round: which is better depends on the "
            "danger penalty and on γ.",
        ),
        BuiltinMap(
            "two-goals",
            """
            . . . . . . .
            g . S . . . G
            . . . . . . .
            """,
            "A small goal (⭐ +2) two moves away and the real goal (🏁 +10) four moves the "
            "other way: a robot that never explores settles for the small one.",
        ),
        BuiltinMap(
            "maze",
            """
            S . # . . . .
            . . # . # # .
            . # # . . # .
            . . . . # . .
            # # . # # . #
            . . . # . . .
            . # . . . # G
            """,
            "A 7 × 7 maze: the reward arrives only at the end, so it takes many episodes to "
            "travel back along the path.",
        ),
        BuiltinMap(
            "slippery",
            """
            S . . .
            . X . X
            . . . X
            X . . G
            """,
            "FrozenLake 4 × 4 in rewardlab's rules: the ice is slippery (a move goes sideways "
            "2 times in 3), holes end the episode, only the goal pays (+1).",
            {
                "rewards": Rewards(goal=1.0, step=0.0, wall=0.0, danger=0.0),
                "danger": DangerMode.END,
                "slip": 2 / 3,
            },
        ),
    )
}

LINE_MAPS: dict[str, tuple[str, dict[str, Any]]] = {
    "line": ("The chapter's 1-D robot (8.13): positions 0–4, goal at 4.", {}),
    "line-danger": (
        "The 1-D robot of 8.10 with danger at position 2 (−10, the robot carries on).",
        {"danger": 2},
    ),
}


def map_names() -> list[str]:
    """Every built-in map name, grid maps first."""
    return [*BUILTIN_MAPS, *LINE_MAPS]


def map_summary(name: str) -> str:
    """One sentence about a built-in map."""
    if name in LINE_MAPS:
        return LINE_MAPS[name][0]
    return BUILTIN_MAPS[name].summary


def load_map(name_or_path: str | Path = "chapter", **settings: Any) -> World:
    """Load a built-in map by name, or a map file by path.

    Args:
        name_or_path: a built-in name (see :func:`map_names`) or a path to a map file.
        settings: overrides of the world's settings (``rewards``, ``slip``, ``danger``,
            ``shaping``, ``max_steps``, …); ``None`` values are ignored.

    Returns:
        A :class:`GridWorld`, or a :class:`LineWorld` for the ``line`` maps.

    Raises:
        MapNotFoundError: the name is not built in and no such file exists.
        LayoutError: the file's text breaks a map rule.
    """
    overrides = {key: value for key, value in settings.items() if value is not None}
    name = str(name_or_path)
    kind = LineWorld if name in LINE_MAPS else GridWorld
    refuse_unknown(
        overrides, set(kind.__dataclass_fields__) - {"name", "layout"}, f"the {name} map"
    )
    if name in LINE_MAPS:
        return LineWorld(name=name, **{**LINE_MAPS[name][1], **overrides})
    if name in BUILTIN_MAPS:
        builtin = BUILTIN_MAPS[name]
        return GridWorld(
            layout=parse_layout(builtin.text), name=name, **{**builtin.settings, **overrides}
        )
    path = Path(name)
    if not path.exists():
        raise MapNotFoundError(
            f"no built-in map or file named {name!r}; built-in maps are "
            f"{', '.join(map_names())}, or give the path of a map file"
        )
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise MapNotFoundError(f"cannot read map file {name!r}: {error}") from None
    try:
        layout = parse_layout(text)
    except LayoutError as error:
        raise LayoutError(f"{name}: {error}") from None
    return GridWorld(layout=layout, name=path.stem, **overrides)
