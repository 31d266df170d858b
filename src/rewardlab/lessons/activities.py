"""Checkers for the chapter's hands-on activities (8.16), with advice a learner can act on.

- Activity 1, reward table: the learner's table (options, or a ``.json``/``.toml``/``.csv``
  file) is tried on the classroom map. Every finding comes from what the optimal robot
  does under it (value iteration, then the greedy walk from the door): whether it reaches
  the charging station, in how many steps against the shortest route, whether it walks
  through danger or bumps walls on purpose. A table's numbers alone prove little: a goal
  of +4 looks small next to danger −10, yet the robot still arrives by the shortest route.
  Where equally good moves lead both through danger and round it (or to the goal and to
  the small goal), the finding says it is a tie instead of trusting the path drawn; the
  danger reward of that tie, d*, is exact (:mod:`rewardlab.lessons.routes`). A goal that
  pays nothing or less gets a remark (quiz question 8) and what the robot then does.
- Activity 2, grid world: a map file gets a validation report (the map rules, the
  activity's 5 × 5 with start, goal and danger) and the same best-robot findings as
  Activity 1 under the learner's reward table.
- Activity 3, Q-table: an array (a ``.npy`` file, or a ``.csv``/``.txt`` of numbers) must
  be 6 states × 4 actions of finite numbers; zeros are the usual start, and any other
  start is explained (e.g. optimistic initial values).

Files are read as data only: ``.npy`` with ``allow_pickle=False``, text with
``np.loadtxt``, tables with ``json``/``tomllib``/``csv``. Nothing handed in is executed.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.gridworld import GridWorld
from rewardlab.envs.layout import DANGER, GOAL, SMALL_GOAL, parse_layout
from rewardlab.envs.maps import World, load_map
from rewardlab.envs.mdp import Ending, Event, TabularMDP, place
from rewardlab.envs.numbers import number, percent, reward
from rewardlab.envs.rewards import Rewards
from rewardlab.errors import ConfigError, ConvergenceError, LayoutError
from rewardlab.lessons import routes
from rewardlab.planning import Rollout, greedy_rollout, value_iteration

Level = Literal["ok", "advice", "problem"]

Q_TABLE_SHAPE = (6, 4)
"""Activity 3: 6 states × 4 actions (up, right, down, left)."""
Q_TABLE_ACTIONS = ("up", "right", "down", "left")
ACTIVITY_SIDE = 5
"""Activity 2 asks for a 5 × 5 grid."""
TABLE_EVENTS = ("goal", "step", "wall", "danger", "small_goal")
"""What a reward table may name: chapter 8.5's four situations and the small goal (``g``)."""


@dataclass(frozen=True)
class Finding:
    """One thing a checker noticed: ``ok``, ``advice`` (worth changing) or ``problem``."""

    level: Level
    message: str
    about: str = ""
    """``"map"`` for Activity 2's checks of the map itself, so they can be shown apart."""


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
            "findings": [
                {"level": f.level, "message": f.message, **({"about": f.about} if f.about else {})}
                for f in self.findings
            ],
            "drawing": self.drawing,
            **self.details,
        }


# --- Reward tables (activities 1 and 2) ---------------------------------------------------


def load_reward_table(path: str | Path) -> dict[str, float]:
    """Read a learner's reward table: event name → reward, nothing run.

    ``.json``: one object, ``{"goal": 10, "step": -1}``. ``.toml``: ``goal = 10`` lines.
    ``.csv``: ``event,reward[,reason]`` rows, like the chapter's table (a header row
    ``event,reward,reason`` and ``#`` comments are skipped). Events left out keep the map's
    default; the names are :data:`TABLE_EVENTS`.

    Raises:
        ConfigError: one line naming the file, and the line or event that is wrong.
    """
    file = Path(path)
    reader = _TABLE_READERS.get(file.suffix.lower())
    if reader is None:
        raise ConfigError(
            f"{file}: a reward table is a .json, .toml or .csv file, e.g. "
            'my-rewards.json holding {"goal": 10, "step": -1}',
            field="table",
        )
    try:
        text = file.read_text(encoding="utf-8")
    except OSError as error:
        raise ConfigError(
            f"cannot read the reward table {str(file)!r}: {error.strerror or error}", field="table"
        ) from None
    except UnicodeDecodeError:
        raise ConfigError(f"{file} is not UTF-8 text", field="table") from None
    return _table_values(reader(text, file), file)


Entry = tuple[str, object, str]
"""One reward a file names: (event, value, where in the file, e.g. ``"line 3"``)."""


class _Pairs(list[tuple[str, Any]]):
    """A JSON object's (key, value) pairs in order, so repeated keys can be caught."""


def _read_json(text: str, file: Path) -> list[Entry]:
    try:
        data = json.loads(text, object_pairs_hook=_Pairs)
    except json.JSONDecodeError as error:
        raise ConfigError(f"{file} is not valid JSON: {error}", field="table") from None
    if not isinstance(data, _Pairs):
        raise ConfigError(
            f'{file} must hold one JSON object such as {{"goal": 10, "step": -1}}', field="table"
        )
    return [(str(name), value, "") for name, value in data]


def _read_toml(text: str, file: Path) -> list[Entry]:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"{file} is not valid TOML: {error}", field="table") from None
    return [(name, value, "") for name, value in data.items()]


def _read_csv(text: str, file: Path) -> list[Entry]:
    entries: list[Entry] = []
    for line, row in enumerate(csv.reader(text.splitlines()), start=1):
        cells = [cell.strip() for cell in row]
        if not any(cells) or cells[0].startswith("#"):
            continue
        if not entries and cells[0].lower() == "event":
            continue  # the header row
        if len(cells) < 2:
            raise ConfigError(
                f"{file} line {line}: expected event,reward[,reason], got {','.join(row)!r}",
                field="table",
            )
        try:
            value: object = float(cells[1])
        except ValueError:
            value = cells[1]
        entries.append((cells[0], value, f"line {line}"))
    return entries


_TABLE_READERS: dict[str, Callable[[str, Path], list[Entry]]] = {
    ".json": _read_json,
    ".toml": _read_toml,
    ".csv": _read_csv,
}


def _table_values(entries: list[Entry], file: Path) -> dict[str, float]:
    if not entries:
        raise ConfigError(
            f"{file} names no rewards; give at least one of {', '.join(TABLE_EVENTS)}",
            field="table",
        )
    values: dict[str, float] = {}
    for name, value, where in entries:
        at = f"{file} {where}" if where else str(file)
        if name not in TABLE_EVENTS:
            raise ConfigError(
                f"{at}: unknown event {name!r}; a reward table names {', '.join(TABLE_EVENTS)}",
                field=name,
            )
        if name in values:
            raise ConfigError(f"{at}: {name!r} is given twice", field=name)
        values[name] = _reward_number(name, value, at)
    return values


def _reward_number(name: str, value: object, at: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(
            f"{at}: the reward for {name!r} must be a number, got {value!r}", field=name
        )
    if not math.isfinite(value):
        raise ConfigError(
            f"{at}: the reward for {name!r} must be a finite number, got {value!r}", field=name
        )
    return float(value)


def reward_table(given: Rewards | Mapping[str, float] | None, defaults: Rewards) -> Rewards:
    """The learner's values over ``defaults`` (the map's own table), unknown names refused."""
    if isinstance(given, Rewards):
        return given
    values = dict(given or {})
    for name in values:
        if name not in TABLE_EVENTS:
            raise ConfigError(
                f"unknown event {name!r}; a reward table names {', '.join(TABLE_EVENTS)}",
                field=name,
            )
    return dataclasses.replace(defaults, **values)


def events_used(world: World) -> list[str]:
    """The table's events that can happen on ``world`` (a map without ``X`` never pays danger)."""
    cells = "".join(world.rows())
    mdp = world.mdp()
    bumps = mdp.event is not None and bool(np.any((mdp.event == Event.WALL) & (mdp.prob > 0)))
    happens = {
        "goal": GOAL in cells,
        "step": True,
        "wall": bumps,
        "danger": DANGER in cells,
        "small_goal": SMALL_GOAL in cells,
    }
    return [name for name in TABLE_EVENTS if happens[name]]


# --- The best robot under a reward table -------------------------------------------------


@dataclass(frozen=True)
class BestRobot:
    """The optimal robot's walk from the start, and the routes it could have taken."""

    walk: Rollout
    """The greedy walk, among equally good moves taking the one that arrives soonest."""
    shortest: int | None
    """Fewest moves from the start to where the walk arrives (else to the nearest goal)."""
    shortest_safe: int | None
    """The same, never entering danger; ``None`` when every route crosses danger."""
    danger_cells: list[int]
    """The danger cells the walk enters, in order (with restarts, not where it lands)."""
    gamma: float = 0.9
    dawdle: Rollout | None = None
    """The greedy walk taking the first of equally good moves, when it never arrives
    although ``walk`` does: wandering scores as well as arriving."""
    arrival_chance: float | None = None
    """On a slippery map, the chance its best moves reach the goal within the time limit."""
    safe_danger: float | None = None
    """d*, exact: the danger reward at which a safe route and a route through danger are
    equally good (below it the best robot keeps off danger). Given when the walk goes
    through danger though a safe route exists, or when the table is at the tie."""
    danger_tie: bool = False
    """Under the table, a safe route and a route through danger to where the walk arrives
    are both optimal: the best robot may go either way."""
    goal_tie: bool = False
    """Reaching the goal and stopping at the small goal are both optimal."""
    safe_route: Rollout | None = None
    """The walk the best robot takes below d* (danger moves forbidden)."""
    value: float | None = None
    """The walk's exact discounted return from the start, V*(start) (moves never slip)."""
    without_goal: float | None = None
    """When the goal pays nothing or less: the best return that never reaches the goal."""

    def to_dict(self) -> dict[str, Any]:
        walk = self.walk
        return {
            "path": walk.states,
            "steps": walk.steps,
            "shortest_steps": self.shortest,
            "shortest_safe_steps": self.shortest_safe,
            "total_reward": walk.total_reward,
            "ending": walk.ending.label,
            "reached_goal": walk.reached_goal,
            "loop": walk.loop,
            "wall_bumps": walk.events.count("wall"),
            "enters_danger": bool(self.danger_cells),
            "danger_cells": self.danger_cells,
            "dawdling_scores_as_well": self.dawdle is not None,
            "arrival_chance": self.arrival_chance,
            "danger_for_a_safe_route": self.safe_danger,
            "danger_tie": self.danger_tie,
            "goal_tie": self.goal_tie,
            "start_value": self.value,
            "verdict": walk.verdict(),
        }


def best_robot(world: World, gamma: float) -> BestRobot:
    """Solve ``world`` exactly (value iteration) and walk its greedy policy from the start.

    Where several moves are equally good, the walk takes the one that arrives (at the goal
    or the small goal) in the fewest of those moves, so "it never arrives" means no best
    behaviour arrives; the ties that remain are found along the optimal moves and said.

    Raises:
        ConvergenceError: with γ = 1 the values do not settle (e.g. wandering pays).
    """
    mdp = world.mdp()
    plan = value_iteration(world, gamma=gamma)
    best = plan.optimal_actions()
    soonest = routes.soonest_first(mdp, best)
    walk = greedy_rollout(mdp, soonest, exact=True)
    first_best = greedy_rollout(mdp, plan.q, exact=True)
    arrives = walk.ending in routes.ARRIVALS
    target = walk.states[-1] if arrives else None
    safe = routes.fewest_moves(mdp, target, avoid_danger=True)
    robot = BestRobot(
        walk,
        routes.fewest_moves(mdp, target, avoid_danger=False),
        safe,
        _danger_entered(world, walk, 0, walk.steps),
        gamma,
        first_best if arrives and first_best.ending not in routes.ARRIVALS else None,
    )
    if walk.stochastic:
        chance = _arrival_chance(mdp, np.argmax(soonest, axis=1), world.max_steps)
        return dataclasses.replace(robot, arrival_chance=chance)
    along = routes.endings_along(mdp, best)
    danger_tie = arrives and {(walk.ending, True), (walk.ending, False)} <= along
    crosses = arrives and "danger" in walk.events and safe is not None
    threshold = routes.danger_threshold(world, gamma) if crosses or danger_tie else None
    without_goal = None
    if world.rewards.goal <= 0:
        elsewhere = routes.best_without(mdp, gamma, routes.intended(mdp).ending == Ending.GOAL)
        without_goal = None if elsewhere is None else routes.discounted(elsewhere, gamma)
    return dataclasses.replace(
        robot,
        safe_danger=None if threshold is None else threshold.danger,
        danger_tie=danger_tie,
        goal_tie={Ending.GOAL, Ending.SMALL_GOAL} <= {ending for ending, _ in along},
        safe_route=None if threshold is None else threshold.safe,
        value=routes.discounted(walk, gamma),
        without_goal=without_goal,
    )


def danger_for_a_safe_route(world: World, gamma: float) -> float | None:
    """d*: the danger reward at which a safe route and a route through danger are equally good.

    Exact (see :func:`rewardlab.lessons.routes.danger_threshold`): below d* the best robot
    takes a safe route, at d* it may go either way (a tie). Given for a world whose moves
    never slip and whose best robot goes through danger under its own table, or may;
    ``None`` otherwise, or when no safe route exists.
    """
    threshold = routes.danger_threshold(world, gamma)
    return None if threshold is None else threshold.danger


def _arrival_chance(mdp: TabularMDP, policy: NDArray[np.int64], steps: int) -> float:
    """The chance that following ``policy`` from the start reaches the goal within ``steps``."""
    rows = np.arange(mdp.n_states)
    prob, there = mdp.prob[rows, policy], mdp.next_state[rows, policy]
    goal, ends = mdp.goal[rows, policy], mdp.terminated[rows, policy]
    chance = np.zeros(mdp.n_states)
    for _ in range(steps):
        chance = (prob * np.where(goal, 1.0, np.where(ends, 0.0, chance[there]))).sum(axis=1)
    return float(chance @ mdp.start)


def _entered_cell(world: World, state: int, action: int) -> int:
    # The cell the move aims at: a restart sends the robot elsewhere, but this is where it stepped.
    n_cols = world.shape[1]
    row, col = divmod(state, n_cols)
    d_row, d_col = world.deltas[action]
    return (row + d_row) * n_cols + (col + d_col)


def _bumped(world: World, state: int, action: int) -> str:
    n_rows, n_cols = world.shape
    row, col = divmod(state, n_cols)
    d_row, d_col = world.deltas[action]
    inside = 0 <= row + d_row < n_rows and 0 <= col + d_col < n_cols
    return "a wall" if inside else "the edge of the map"


def _where(world: World, state: int) -> str:
    return place(world.shape, state, line=world.mdp().line)


def _cells(world: World, states: list[int]) -> str:
    named = [_where(world, s) for s in states[:3]]
    more = f" and {len(states) - 3} more" if len(states) > 3 else ""
    return "; ".join(named) + more


def best_robot_findings(world: World, robot: BestRobot) -> list[Finding]:
    """What the optimal robot does, each finding read off its walk and the map's routes."""
    if robot.arrival_chance is not None:
        # Slips decide where it goes: the walk shows intentions, so judge how often it arrives.
        return [*_slippery(world, robot), *_goal_not_positive(world, robot)]
    arrives = robot.walk.ending in routes.ARRIVALS
    found = [_arrives(world, robot) if arrives else _never_arrives(world, robot)]
    found.extend(_goal_not_positive(world, robot))
    found.extend(_dawdling(world, robot))
    found.extend(_danger_findings(world, robot))
    found.extend(_goal_choice(world, robot))
    return found


def _arrives(world: World, robot: BestRobot) -> Finding:
    walk, shortest, safe = robot.walk, robot.shortest, robot.shortest_safe
    steps = walk.steps
    total = f"total reward {reward(walk.total_reward)}"
    slips = " if no move slips" if walk.stochastic else ""
    reaches = f"it reaches {walk.ending.noun} in {steps} steps{slips}"
    if steps == shortest:
        return Finding("ok", f"{reaches}, the shortest route ({total})")
    if steps == safe and not robot.danger_cells:
        return Finding(
            "ok",
            f"{reaches} ({total}): {steps - (shortest or 0)} more than the shortest route "
            f"({shortest}), to keep off danger",
        )
    return Finding(
        "advice",
        f"{reaches} though the shortest route takes {shortest} ({total}): under your table "
        "the long way scores at least as well as the short one",
    )


def _never_arrives(world: World, robot: BestRobot) -> Finding:
    walk = robot.walk
    away = f"the goal {robot.shortest} moves away" if robot.shortest else "the goal"
    # The walk prefers arriving among equally good moves, so not arriving is strictly better.
    if walk.terminated:
        what = (
            f"it ends the episode in {walk.ending.noun} at {_where(world, walk.states[-1])} "
            f"after {walk.steps} steps, on purpose"
        )
    elif walk.loop:
        first = _loop_start(walk)
        what = f"{_loop_kind(world, walk, first)}, {reward(sum(walk.rewards[first:]))} each time"
    else:
        return Finding(
            "problem",
            f"it never arrives: it is still walking after {walk.steps} steps, the time limit",
        )
    return Finding(
        "problem",
        f"it never arrives: {what}; under your table that is worth more to it than reaching {away}",
    )


def _goal_not_positive(world: World, robot: BestRobot) -> list[Finding]:
    """Quiz question 8: reaching the goal should normally pay a (large) positive reward."""
    goal = world.rewards.goal
    if goal > 0 or GOAL not in "".join(world.rows()):
        return []
    said = (
        f"the goal pays {reward(goal)}: a robot reaching the goal should normally receive a "
        "positive reward (quiz question 8)"
    )
    walk = robot.walk
    if robot.arrival_chance == 0:
        does = "its best moves never reach it"
    elif robot.arrival_chance is not None:
        does = f"its best moves reach it {percent(robot.arrival_chance)} of the time"
    elif walk.ending is Ending.SMALL_GOAL:
        does = "the best robot stops at the small goal (g) instead"
    elif walk.ending is not Ending.GOAL:
        does = "the best robot never reaches it"
    elif robot.value is None or robot.without_goal is None:
        does = "the best robot still reaches it: anything else is worth even less to it"
    elif routes.ties(robot.value, robot.without_goal):
        does = (
            "reaching it and never reaching it are equally good (a tie): from the start "
            f"both are worth {number(robot.value)} (γ = {robot.gamma:g})"
        )
    else:
        does = (
            "the best robot still reaches it, because anything else is worth even less: "
            f"from the start, arriving is worth {number(robot.value)} (γ = {robot.gamma:g}) "
            "and the best it can do without reaching the goal is worth "
            f"{number(robot.without_goal)}"
        )
    return [Finding("advice", f"{said}; here {does}")]


def _loop_start(walk: Rollout) -> int:
    """Where the repeated stretch begins: a deterministic walk back at a cell goes round forever."""
    return walk.states.index(walk.states[-1]) if walk.loop else walk.steps


def _loop_kind(world: World, walk: Rollout, first: int) -> str:
    events, states, actions = walk.events[first:], walk.states[first:-1], walk.actions[first:]
    if "wall" in events:
        i = events.index("wall")
        return (
            f"it bumps into {_bumped(world, states[i], actions[i])} ({world.arrows[actions[i]]}) "
            f"at {_where(world, states[i])} over and over, on purpose"
        )
    if "danger" in events:
        i = events.index("danger")
        cell = _entered_cell(world, states[i], actions[i])
        return f"it steps into danger at {_where(world, cell)} over and over, on purpose"
    if len(states) == 2:
        a, b = (_where(world, s) for s in states)
        return f"it goes back and forth between {a} and {b} forever"
    return f"it goes round in circles through {len(states)} cells forever"


def _dawdling(world: World, robot: BestRobot) -> list[Finding]:
    """Advice when wandering scores exactly as well as arriving: nothing makes it hurry."""
    if robot.dawdle is None:
        return []
    kind = _loop_kind(world, robot.dawdle, _loop_start(robot.dawdle))
    if robot.gamma == 0:
        remedy = "with γ = 0 it looks only one move ahead; a larger γ lets it see the goal coming"
    elif robot.gamma == 1:
        remedy = "with γ = 1 arriving later is worth as much as now: a cost per move makes it hurry"
    else:
        remedy = "a larger goal makes arriving worth more than wandering"
    return [
        Finding(
            "advice",
            "but wandering scores just as well as arriving: taking the first of its equally "
            f"good moves, {kind}, so a robot that learns these values may never arrive; "
            f"{remedy}",
        )
    ]


def _slippery(world: World, robot: BestRobot) -> list[Finding]:
    chance, limit = robot.arrival_chance or 0.0, world.max_steps
    if chance == 0:
        return [
            Finding(
                "problem",
                f"it never arrives: its best moves never reach the goal within {limit} steps",
            )
        ]
    return [
        Finding(
            "ok",
            f"its moves may slip, so the path drawn is only what it aims for: its best moves "
            f"reach the goal {percent(chance)} of the time within {limit} steps",
        )
    ]


def _danger_findings(world: World, robot: BestRobot) -> list[Finding]:
    walk, cells = robot.walk, robot.danger_cells
    if DANGER not in "".join(world.rows()):
        return []
    if robot.danger_tie:
        return [_danger_tie(world, robot)]
    if not cells:
        return [Finding("ok", "it never steps on danger")]
    if walk.ending not in routes.ARRIVALS:
        return _danger_on_the_way(world, walk)
    where = _cells(world, cells)
    safe = robot.shortest_safe
    if safe is None:
        return [
            Finding(
                "ok", f"it crosses danger at {where} because every route to {walk.ending.noun} does"
            )
        ]
    below = _below_the_tie(robot)
    if below:
        saves = f"to save {safe - walk.steps} steps over" if safe > walk.steps else "rather than"
        return [
            Finding(
                "advice",
                f"it walks through danger at {where} {saves} the safe route ({safe} steps); "
                f"{below}",
            )
        ]
    return [
        Finding(
            "advice",
            f"it walks through danger at {where} though there is a safe route ({safe} steps)",
        )
    ]


def _takes_safe_route(robot: BestRobot) -> bool:
    """Below d* the best robot keeps off danger and still arrives where it does now."""
    route = robot.safe_route
    walk = robot.walk
    return (
        robot.safe_danger is not None
        and route is not None
        and route.ending is walk.ending
        and route.states[-1] == walk.states[-1]
    )


def _danger_number(danger: float) -> tuple[str, bool]:
    """d* as the lab writes a reward, and whether that text is d* exactly (not rounded)."""
    return reward(danger), routes.ties(danger, round(danger, 2))


def _below_the_tie(robot: BestRobot) -> str:
    """Where the safe route takes over, for a walk that goes through danger and need not."""
    if not _takes_safe_route(robot):
        return ""
    assert robot.safe_danger is not None and robot.safe_route is not None
    route = robot.safe_route
    which = (
        "the safe route"
        if route.steps == robot.shortest_safe
        else f"a safe route ({route.steps} steps)"
    )
    text, exact = _danger_number(robot.safe_danger)
    if exact:
        return (
            f"below danger {text} it would take {which}; at exactly {text} a safe route and a "
            "route through danger are equally good (a tie)"
        )
    return (
        f"a safe route and a route through danger are equally good (a tie) at danger ≈ {text}; "
        f"below that it would take {which}"
    )


def _danger_tie(world: World, robot: BestRobot) -> Finding:
    """The table is at the tie: the best robot may keep off danger or walk through it."""
    walk = robot.walk
    route = robot.safe_route if _takes_safe_route(robot) else None
    steps = route.steps if route is not None else robot.shortest_safe
    if robot.danger_cells:
        opening = "it may walk through danger"
        drawn = f"the path drawn goes through danger at {_cells(world, robot.danger_cells)}"
        safe = f"a safe route ({steps} steps)"
    else:
        opening = "it may step on danger"
        drawn = "the path drawn keeps off danger"
        safe = "a safe route"
    lower = ""
    if robot.safe_danger is not None:
        text, exact = _danger_number(robot.safe_danger)
        lower = (
            f"; below {text} it would take a safe route"
            if exact
            else ("; with any lower danger reward it would take a safe route")
        )
        opening += f": your danger reward{f', {text},' if exact else ''} is exactly the tie"
    else:
        opening += ": under your table it is a tie"
    return Finding(
        "advice",
        f"{opening}, where {safe} and a route through danger to {walk.ending.noun} are equally "
        f"good, so the best robot may go either way ({drawn}){lower}",
    )


def _danger_on_the_way(world: World, walk: Rollout) -> list[Finding]:
    # Danger inside the loop is the arrival finding already; name only what comes before it.
    first = _loop_start(walk)
    looped = set(_danger_entered(world, walk, first, walk.steps))
    passed = [cell for cell in _danger_entered(world, walk, 0, first) if cell not in looped]
    if not passed:
        return []
    return [Finding("advice", f"on its way it walks through danger at {_cells(world, passed)}")]


def _danger_entered(world: World, walk: Rollout, begin: int, end: int) -> list[int]:
    """The danger cells moves ``begin`` to ``end`` of the walk step into, each once, in order."""
    cells = [
        _entered_cell(world, walk.states[i], walk.actions[i])
        for i in range(begin, end)
        if walk.events[i] == "danger"
    ]
    return list(dict.fromkeys(cells))


def _goal_choice(world: World, robot: BestRobot) -> list[Finding]:
    walk = robot.walk
    cells = "".join(world.rows())
    if walk.ending not in routes.ARRIVALS or SMALL_GOAL not in cells or GOAL not in cells:
        return []
    if robot.goal_tie:
        return [
            Finding(
                "advice",
                "reaching the goal (G) and stopping at the small goal (g) are equally good under "
                "your table (a tie), so the best robot may do either (the path drawn ends at "
                f"{walk.ending.noun})",
            )
        ]
    if walk.ending is Ending.SMALL_GOAL:
        return [Finding("advice", "it stops at the small goal (g) and never reaches the goal (G)")]
    return [Finding("ok", "it goes for the goal (G) rather than the small goal (g)")]


def _unused_events(world: World, where: str, given: Mapping[str, float]) -> list[Finding]:
    used = events_used(world)
    missing = {"danger": "danger cells (X)", "small_goal": "small goal (g)", "wall": "walls"}
    return [
        Finding("advice", f"{name} plays no part here: {where} has no {missing[name]}")
        for name in given
        if name not in used and name in missing
    ]


def _tried_on(
    world: World, where: str, given: Mapping[str, float], gamma: float
) -> tuple[list[Finding], str, dict[str, Any]]:
    """Activities 1 and 2 alike: the table, then what the best robot does with it on ``world``."""
    used = events_used(world)
    details: dict[str, Any] = {
        "rewards": world.rewards.as_dict(),
        "events": used,
        "given": sorted(given),
        "defaults_used": [name for name in used if name not in given],
        "gamma": gamma,
    }
    found = _unused_events(world, where, given)
    try:
        robot = best_robot(world, gamma)
    except ConvergenceError as error:
        return [*found, Finding("problem", f"there is no best robot to show: {error}")], "", details
    found.extend(best_robot_findings(world, robot))
    return found, _path_drawing(world, robot.walk), {**details, **robot.to_dict()}


def _path_drawing(world: World, rollout: Rollout) -> str:
    """The map with an arrow on each cell the path leaves, showing only the route."""
    along: list[int | None] = [None] * world.n_states
    for state, action in zip(rollout.states, rollout.actions, strict=False):
        along[state] = action
    return world.draw(policy=along)


def _given(rewards: Rewards | Mapping[str, float] | None, world: World) -> dict[str, float]:
    """The values the learner chose: all the map uses for a whole table, else those named."""
    if isinstance(rewards, Rewards):
        return {name: rewards.as_dict()[name] for name in events_used(world)}
    return dict(rewards or {})


def check_reward_table(
    rewards: Rewards | Mapping[str, float] | None = None,
    *,
    map_name: str = "classroom",
    gamma: float = 0.9,
) -> ActivityReport:
    """Activity 1: what does the best robot on ``map_name`` do under this reward table?

    ``rewards`` is a full table, or the values the learner gave (event → reward, the
    rest from the map's own table). Every finding is read off the exact optimal walk from
    the start: arrives or not (loops, bumps walls, ends in danger), how many steps against
    the shortest route, and whether it walks through danger.
    """
    defaults = load_map(map_name).rewards
    world = load_map(map_name, rewards=reward_table(rewards, defaults))
    found, drawing, details = _tried_on(
        world, f"the {world.name} map", _given(rewards, world), gamma
    )
    return ActivityReport(1, "Reward table", found, drawing, {"map": world.name, **details})


def check_grid(
    source: str | Path,
    *,
    rewards: Rewards | Mapping[str, float] | None = None,
    gamma: float = 0.9,
) -> ActivityReport:
    """Activity 2: validate a grid design (a map file, or map text) and try a reward table on it.

    A map that breaks the rules is reported as a problem (with the parser's message),
    never raised: the report is the answer. The reward table (``rewards``, else the
    chapter's) gets the same findings as in Activity 1.
    """
    text = _read_text(source)
    try:
        layout = parse_layout(text)
    except LayoutError as error:
        return ActivityReport(2, "Grid world", [Finding("problem", str(error), "map")])
    found = [
        Finding("ok", "the map follows the rules: rectangular, one start, a reachable goal", "map")
    ]
    if (layout.n_rows, layout.n_cols) != (ACTIVITY_SIDE, ACTIVITY_SIDE):
        found.append(
            Finding(
                "advice",
                f"the map is {layout.n_rows} × {layout.n_cols}; the activity asks for "
                f"{ACTIVITY_SIDE} × {ACTIVITY_SIDE}",
                "map",
            )
        )
    dangers = sum(1 for _, _, char in layout.cells() if char == DANGER)
    if dangers == 0:
        found.append(
            Finding(
                "advice",
                "there is no danger cell; the activity asks for some (mark them 'X')",
                "map",
            )
        )
    else:
        found.append(Finding("ok", f"{dangers} danger cell{'s' if dangers > 1 else ''}", "map"))
    table = reward_table(rewards, Rewards())
    world = GridWorld(layout=layout, rewards=table, name="your grid")
    tried, drawing, details = _tried_on(world, "your grid", _given(rewards, world), gamma)
    return ActivityReport(
        2, "Grid world", found + tried, drawing, {"map": layout.to_text(), **details}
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


# --- Q-tables (activity 3) ----------------------------------------------------------------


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
    """Activity 3: a Q-table with 6 states and 4 actions of finite numbers.

    Zeros (``np.zeros((6, 4))``) are the chapter's start; any other finite start is
    accepted and said what it does to the robot's first choices.
    """
    array = np.asarray(table)
    found = [_shape_finding(array.shape)]
    if not np.issubdtype(array.dtype, np.number) or np.issubdtype(array.dtype, np.complexfloating):
        found.append(Finding("problem", f"the values are {array.dtype}, not real numbers"))
    else:
        found.append(_dtype_finding(array.dtype))
        found.append(_start_values(array))
    details = {"shape": list(array.shape), "dtype": str(array.dtype)}
    return ActivityReport(3, "Q-table", found, details=details)


def _shape_finding(shape: tuple[int, ...]) -> Finding:
    if shape == Q_TABLE_SHAPE:
        return Finding("ok", "shape (6, 4): one row per state, one column per action")
    if shape == Q_TABLE_SHAPE[::-1]:
        return Finding(
            "problem",
            "shape (4, 6) is the wrong way round: rows are states and columns actions, "
            "so write np.zeros((6, 4))",
        )
    return Finding(
        "problem",
        f"shape {shape}; a table for 6 states and 4 actions has shape (6, 4): np.zeros((6, 4))",
    )


def _dtype_finding(dtype: np.dtype[Any]) -> Finding:
    if np.issubdtype(dtype, np.floating):
        return Finding("ok", f"the values are floating point ({dtype})")
    return Finding(
        "advice",
        f"the values are {dtype}: an integer table would cut an update like 1.45 down to 1; "
        "np.zeros gives floats",
    )


def _start_values(array: NDArray[Any]) -> Finding:
    """What the starting values mean: the chapter starts at zero, but any finite start learns."""
    values = array.astype(np.float64)
    bad = int(np.count_nonzero(~np.isfinite(values)))
    if bad:
        return Finding(
            "problem",
            f"{bad} value{'s are' if bad > 1 else ' is'} not finite (nan or inf); a Q-table "
            "holds real numbers, e.g. np.zeros((6, 4))",
        )
    low, high = float(values.min()), float(values.max())
    if low == high == 0.0:
        return Finding("ok", "every value starts at zero: the robot knows nothing yet")
    if low == high:
        return Finding("ok", _uniform_start(low))
    return Finding("ok", _uneven_start(values, low, high))


def _uniform_start(value: float) -> str:
    if value > 0:
        # Sutton & Barto §2.6: a start above what actions earn makes each tried action disappoint.
        return (
            f"every value starts at {value:+g}: if that is more than any action really earns, "
            "these are optimistic initial values; every action the robot tries disappoints it, "
            "so it tries the others too, which encourages exploration early on (Sutton & Barto "
            f"§2.6). Python's train(..., q_init={value:g}) starts the same way"
        )
    return (
        f"every value starts at {value:+g}: if that is less than the actions really earn, "
        "the first action that pays more looks better than all untried ones, so a greedy robot "
        f"keeps repeating it and explores less. Python's train(..., q_init={value:g}) starts "
        "the same way"
    )


def _uneven_start(values: NDArray[np.float64], low: float, high: float) -> str:
    first = Q_TABLE_ACTIONS[int(np.argmax(values[0]))] if values.shape == Q_TABLE_SHAPE else ""
    example = f" (in state 0: {first})" if first else ""
    return (
        f"the values start unequal, from {low:+g} to {high:+g}: the robot starts with "
        f"preferences, and until it learns, a greedy robot picks each row's largest value"
        f"{example}; learning moves every value toward what the action really earns"
    )
