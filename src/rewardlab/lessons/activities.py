"""Checkers for the chapter's hands-on activities (8.16), with advice a learner can act on.

- Activity 1, reward table: the signs and the order of the values, then the proof: the
  optimal robot on the classroom map under *your* table (does it reach the charging
  station, does it cross the wet floor?).
- Activity 2, grid world: a map file gets a validation report (the map rules, the
  activity's 5 × 5 with start, goal and danger) and its optimal path drawn.
- Activity 3, Q-table: an array (a ``.npy`` file, or a ``.csv``/``.txt`` of numbers) must
  be 6 states × 4 actions of zeros, as ``np.zeros((6, 4))`` makes.

Files are read as data only: ``.npy`` with ``allow_pickle=False``, text with
``np.loadtxt``. Nothing a learner hands in is ever executed.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.gridworld import GridWorld
from rewardlab.envs.layout import DANGER, parse_layout
from rewardlab.envs.maps import World, load_map
from rewardlab.envs.rewards import Rewards
from rewardlab.errors import ConfigError, LayoutError
from rewardlab.planning import Rollout, greedy_rollout, value_iteration

Level = Literal["ok", "advice", "problem"]

Q_TABLE_SHAPE = (6, 4)
"""Activity 3: 6 states × 4 actions (up, right, down, left)."""
ACTIVITY_SIDE = 5
"""Activity 2 asks for a 5 × 5 grid."""


@dataclass(frozen=True)
class Finding:
    """One thing a checker noticed: ``ok``, ``advice`` (worth changing) or ``problem``."""

    level: Level
    message: str


@dataclass(frozen=True)
class ActivityReport:
    """What a checker found, and a drawing where one helps."""

    activity: int
    title: str
    findings: list[Finding]
    drawing: str = ""
    """Emoji text, e.g. the optimal path on the learner's grid."""
    details: dict[str, Any] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        """No problems (advice does not fail an activity)."""
        return all(f.level != "problem" for f in self.findings)

    def to_dict(self) -> dict[str, Any]:
        return {
            "activity": self.activity,
            "title": self.title,
            "passed": self.passed,
            "findings": [{"level": f.level, "message": f.message} for f in self.findings],
            "drawing": self.drawing,
            **self.details,
        }


def _path_drawing(world: World, rollout: Rollout) -> str:
    """The map with an arrow on each cell the path leaves, showing only the route."""
    along: list[int | None] = [None] * world.n_states
    for state, action in zip(rollout.states, rollout.actions, strict=False):
        along[state] = action
    return world.draw(policy=along)


def _optimal_walk(world: World, gamma: float) -> tuple[Rollout, dict[str, Any]]:
    plan = value_iteration(world, gamma=gamma)
    rollout = greedy_rollout(world.mdp(), plan.q)
    details = {
        "path": rollout.states,
        "steps": rollout.steps,
        "total_reward": rollout.total_reward,
        "reached_goal": rollout.reached_goal,
        "enters_danger": "danger" in rollout.events,
        "verdict": rollout.verdict(),
    }
    return rollout, details


def _walk_findings(rollout: Rollout, where: str) -> list[Finding]:
    if not rollout.reached_goal:
        # Rollout.verdict() advises training longer, which is no help for an exact plan.
        how = "goes round in circles" if rollout.loop else "stops"
        return [
            Finding(
                "problem",
                f"the best robot on {where} {how} after {rollout.steps} steps and never "
                "reaches the goal: these rewards pay more for not finishing than for finishing",
            )
        ]
    found = [
        Finding(
            "ok",
            f"the best robot on {where} reaches the goal in {rollout.steps} steps "
            f"(total reward {rollout.total_reward:+g})",
        )
    ]
    if "danger" in rollout.events:
        found.append(
            Finding(
                "advice",
                "the best route crosses danger: the danger penalty is too mild to be worth "
                "a detour; make it more negative if the robot must avoid it",
            )
        )
    return found


def check_reward_table(
    rewards: Rewards | Mapping[str, float], *, map_name: str = "classroom", gamma: float = 0.9
) -> ActivityReport:
    """Activity 1: is this reward table one a robot can learn the right thing from?

    Checks the signs (goal positive, every other outcome negative) and the order
    (danger ≤ wall < normal move < 0 < goal), then solves ``map_name`` exactly under the
    table to show what the best possible robot would do with it.
    """
    table = rewards if isinstance(rewards, Rewards) else Rewards.from_dict(dict(rewards))
    goal, step, wall, danger = table.goal, table.step, table.wall, table.danger
    found: list[Finding] = []
    if goal > 0:
        found.append(
            Finding("ok", f"reaching the goal pays {goal:+g}: the desired outcome is rewarded")
        )
    else:
        found.append(
            Finding("problem", f"reaching the goal pays {goal:+g}; it must be positive (e.g. +10)")
        )
    if step > 0:
        found.append(
            Finding(
                "problem",
                f"a normal move pays {step:+g}: the robot earns more by wandering forever than "
                "by finishing; make it a small cost such as -1",
            )
        )
    elif step == 0:
        found.append(
            Finding(
                "advice",
                "a normal move costs nothing, so only discounting pushes the robot to hurry; "
                "a small cost such as -1 favours the shortest path",
            )
        )
    else:
        found.append(Finding("ok", f"a normal move costs {step:+g}: shorter paths score better"))
    if wall >= 0:
        found.append(
            Finding(
                "problem", f"hitting a wall pays {wall:+g}; invalid moves need a penalty (e.g. -5)"
            )
        )
    elif wall >= step:
        found.append(
            Finding(
                "advice",
                f"hitting a wall ({wall:+g}) costs no more than a normal move ({step:+g}), so "
                "bumping is as good as moving; make the wall penalty larger",
            )
        )
    else:
        found.append(Finding("ok", f"hitting a wall ({wall:+g}) is worse than a normal move"))
    if danger >= 0:
        found.append(
            Finding(
                "problem", f"entering danger pays {danger:+g}; it needs a large penalty (e.g. -10)"
            )
        )
    elif danger > wall:
        found.append(
            Finding(
                "advice",
                f"danger ({danger:+g}) is milder than a wall ({wall:+g}); unsafe moves usually "
                "deserve the largest penalty",
            )
        )
    else:
        found.append(Finding("ok", f"danger ({danger:+g}) is the strongest penalty"))
    if goal > 0 and abs(danger) > 0 and goal < abs(danger) / 2:
        found.append(
            Finding(
                "advice",
                f"the goal ({goal:+g}) is small next to the danger penalty ({danger:+g}); "
                "a robot far from the goal may learn that staying safe matters more than arriving",
            )
        )
    world = load_map(map_name, rewards=table)
    rollout, details = _optimal_walk(world, gamma)
    found.extend(_walk_findings(rollout, f"the {world.name} map"))
    return ActivityReport(
        1,
        "Reward table",
        found,
        _path_drawing(world, rollout),
        {"rewards": table.as_dict(), "map": world.name, **details},
    )


def check_grid(
    source: str | Path, *, rewards: Rewards | None = None, gamma: float = 0.9
) -> ActivityReport:
    """Activity 2: validate a grid design (a map file, or map text) and draw its best path.

    A map that breaks the rules is reported as a problem (with the parser's message),
    never raised: the report is the answer.
    """
    text = _read_text(source)
    try:
        layout = parse_layout(text)
    except LayoutError as error:
        return ActivityReport(2, "Grid world", [Finding("problem", str(error))])
    found = [Finding("ok", "the map follows the rules: rectangular, one start, a reachable goal")]
    if (layout.n_rows, layout.n_cols) != (ACTIVITY_SIDE, ACTIVITY_SIDE):
        found.append(
            Finding(
                "advice",
                f"the map is {layout.n_rows} × {layout.n_cols}; the activity asks for "
                f"{ACTIVITY_SIDE} × {ACTIVITY_SIDE}",
            )
        )
    dangers = sum(1 for _, _, char in layout.cells() if char == DANGER)
    if dangers == 0:
        found.append(
            Finding("advice", "there is no danger cell; the activity asks for some (mark them 'X')")
        )
    else:
        found.append(Finding("ok", f"{dangers} danger cell{'s' if dangers > 1 else ''}"))
    world = GridWorld(layout=layout, rewards=rewards or Rewards(), name="your grid")
    rollout, details = _optimal_walk(world, gamma)
    found.extend(_walk_findings(rollout, "your grid"))
    return ActivityReport(
        2,
        "Grid world",
        found,
        _path_drawing(world, rollout),
        {"map": layout.to_text(), "rewards": world.rewards.as_dict(), **details},
    )


def _read_text(source: str | Path) -> str:
    if isinstance(source, Path) or "\n" not in source:
        path = Path(source)
        try:
            return path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as error:
            raise ConfigError(
                f"cannot read the grid file {str(path)!r}: {error}", field="file"
            ) from None
    return source


def load_table(path: str | Path) -> NDArray[Any]:
    """Read an array handed in for Activity 3 without running anything.

    ``.npy`` files (from ``np.save``) are read with pickling refused; ``.csv`` and
    ``.txt`` files are read as numbers (``np.savetxt``, commas or spaces).
    """
    file = Path(path)
    suffix = file.suffix.lower()
    try:
        if suffix == ".npy":
            return np.asarray(np.load(file, allow_pickle=False))
        if suffix in (".csv", ".txt"):
            delimiter = "," if suffix == ".csv" else None
            return np.atleast_2d(np.loadtxt(file, delimiter=delimiter, ndmin=2))
    except (OSError, ValueError) as error:
        raise ConfigError(
            f"cannot read {str(file)!r} as an array: {error}; save it with "
            "np.save('q_table.npy', q_table)",
            field="file",
        ) from None
    raise ConfigError(
        f"{str(file)!r} is neither .npy nor .csv/.txt; save your table with "
        "np.save('q_table.npy', q_table)",
        field="file",
    )


def check_q_table(table: NDArray[Any]) -> ActivityReport:
    """Activity 3: a Q-table with 6 states and 4 actions, all zeros (``np.zeros((6, 4))``)."""
    array = np.asarray(table)
    found: list[Finding] = []
    if array.shape == Q_TABLE_SHAPE:
        found.append(Finding("ok", "shape (6, 4): one row per state, one column per action"))
    elif array.shape == Q_TABLE_SHAPE[::-1]:
        found.append(
            Finding(
                "problem",
                "shape (4, 6) is the wrong way round: rows are states and columns actions, "
                "so write np.zeros((6, 4))",
            )
        )
    else:
        found.append(
            Finding(
                "problem",
                f"shape {array.shape}; a table for 6 states and 4 actions has shape (6, 4): "
                "np.zeros((6, 4))",
            )
        )
    if not np.issubdtype(array.dtype, np.number) or np.issubdtype(array.dtype, np.complexfloating):
        found.append(Finding("problem", f"the values are {array.dtype}, not real numbers"))
    else:
        if np.issubdtype(array.dtype, np.floating):
            found.append(Finding("ok", f"the values are floating point ({array.dtype})"))
        else:
            found.append(
                Finding(
                    "advice",
                    f"the values are {array.dtype}: an integer table would cut an update like "
                    "1.45 down to 1; np.zeros gives floats",
                )
            )
        nonzero = int(np.count_nonzero(array))
        if nonzero == 0:
            found.append(Finding("ok", "every value starts at zero: the robot knows nothing yet"))
        else:
            found.append(
                Finding(
                    "problem",
                    f"{nonzero} value{'s are' if nonzero > 1 else ' is'} not zero; an untrained "
                    "Q-table starts at zero",
                )
            )
    details = {"shape": list(array.shape), "dtype": str(array.dtype)}
    return ActivityReport(3, "Q-table", found, details=details)
