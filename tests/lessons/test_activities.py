"""The activity checkers: what they accept, what they flag, and the advice they give.

Every finding on a reward table is read off what the optimal robot does under it, so
these tests pin the walks (steps, routes, totals) as well as the words.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rewardlab.envs.gridworld import GridWorld
from rewardlab.envs.rewards import Rewards
from rewardlab.errors import ConfigError
from rewardlab.lessons.activities import (
    ActivityReport,
    check_grid,
    check_q_table,
    check_reward_table,
    danger_for_a_safe_route,
    load_table,
)

from ..reference import reference_values

CHAPTER_GRID = "S . . . .\n. . X . .\n. X . . .\n. . . X .\n. . . . G\n"
CLASSROOM = (
    "S . . . . . . .\n"
    ". # # . # # . .\n"
    ". . . . . . X .\n"
    ". # # . # # . .\n"
    ". . X . . . . .\n"
    ". # # . # # . G\n"
)
DETOUR = "S . . . .\n. . . . .\nX X X X .\n. . . . .\nG . . . .\n"
TWO_SHORTCUTS = "S X X X X\n. X . . .\n. . . # .\n. # X X G\n"
"""A shortcut through four danger cells, a route through one, and a safe way round: from
the table's danger −0.25 the first tie found is with the four-cell line, and only the
next one, with the one-cell route, is d*."""
SHORTEST = "it reaches the goal in 12 steps, the shortest route"
MOVES = ((-1, 0), (0, 1), (1, 0), (0, -1))


def _levels(report: ActivityReport) -> list[str]:
    return [f.level for f in report.findings]


def _messages(report: ActivityReport, level: str | None = None) -> list[str]:
    return [f.message for f in report.findings if level is None or f.level == level]


def test_the_chapter_table_passes_on_the_classroom() -> None:
    report = check_reward_table(Rewards())
    assert report.passed and _levels(report) == ["ok", "ok"]
    # Door (0, 0) to charging station (5, 7): 7 moves right, 5 down, 11 × −1 + 10.
    assert (report.details["steps"], report.details["total_reward"]) == (12, -1.0)
    assert report.details["shortest_steps"] == 12
    assert report.details["reached_goal"] and not report.details["enters_danger"]
    assert report.drawing.splitlines()[0].split() == ["→"] * 7 + ["↓"]
    assert _messages(report) == [f"{SHORTEST} (total reward −1)", "it never steps on danger"]


def test_a_small_goal_reward_still_arrives_by_the_shortest_route_without_a_warning() -> None:
    # The old check warned "staying safe matters more than arriving" from the numbers alone
    # (goal +4 next to danger −10), yet the best robot arrives just as before.
    report = check_reward_table({"goal": 4})
    assert report.passed and _levels(report) == ["ok", "ok"]
    assert _messages(report)[0] == f"{SHORTEST} (total reward −7)"
    assert report.details["rewards"]["goal"] == 4.0
    assert report.details["defaults_used"] == ["step", "wall", "danger"]


@pytest.mark.parametrize(
    ("given", "problem", "steps"),
    [
        (
            {"step": 2},
            "it never arrives: it goes back and forth between row 1, column 8 and row 2, column 8 "
            "forever, +4 each time; under your table that is worth more to it than reaching the "
            "goal 12 moves away",
            9,
        ),
        (
            {"wall": 0},
            "it never arrives: it bumps into the edge of the map (↑) at row 1, column 1 over and "
            "over, on purpose, 0 each time; under your table that is worth more to it than "
            "reaching the goal 12 moves away",
            1,
        ),
        (
            {"goal": -20},
            "it never arrives: it goes back and forth between row 1, column 8 and row 2, column 8 "
            "forever, −2 each time; under your table that is worth more to it than reaching the "
            "goal 12 moves away",
            9,
        ),
        (
            {"danger": 5},
            "it never arrives: it steps into danger at row 5, column 3 over and over, on purpose, "
            "+4 each time; under your table that is worth more to it than reaching the goal 12 "
            "moves away",
            8,
        ),
    ],
)
def test_a_robot_that_never_arrives_is_a_problem_saying_what_it_does_instead(
    given: dict[str, float], problem: str, steps: int
) -> None:
    report = check_reward_table(given)
    assert not report.passed
    assert _messages(report, "problem") == [problem]
    assert report.details["reached_goal"] is False and report.details["loop"] is True
    assert report.details["steps"] == steps


def test_when_wandering_ties_with_arriving_the_robot_arrives_with_advice() -> None:
    # γ = 1 and free moves: the goal is worth +10 now or later, so going back and forth is
    # one of the best moves too; the walk arrives, and the advice says why a learner may not.
    report = check_reward_table({"step": 0}, gamma=1.0)
    assert report.passed
    assert _messages(report, "ok")[0] == f"{SHORTEST} (total reward +10)"
    assert _messages(report, "advice") == [
        "but wandering scores just as well as arriving: taking the first of its equally good "
        "moves, it goes back and forth between row 1, column 8 and row 2, column 8 forever, so a "
        "robot that learns these values may never arrive; with γ = 1 arriving later is worth as "
        "much as now: a cost per move makes it hurry"
    ]
    assert report.details["dawdling_scores_as_well"] is True


def test_whether_the_best_route_crosses_danger_depends_on_gamma() -> None:
    # detour: 4 moves straight through one danger cell, or 12 moves round the wall of it.
    short_sighted = check_reward_table(Rewards(), map_name="detour", gamma=0.9)
    assert short_sighted.details["danger_cells"] == [10]
    assert (short_sighted.details["steps"], short_sighted.details["shortest_safe_steps"]) == (4, 12)
    assert _messages(short_sighted) == [
        "it reaches the goal in 4 steps, the shortest route (total reward −2)",
        "it walks through danger at row 3, column 1 to save 8 steps over the safe route "
        "(12 steps); a safe route and a route through danger are equally good (a tie) at "
        "danger ≈ −10.23; below that it would take the safe route",
    ]
    patient = check_reward_table(Rewards(), map_name="detour", gamma=0.99)
    assert patient.details["steps"] == 12 and not patient.details["enters_danger"]
    assert _messages(patient) == [
        "it reaches the goal in 12 steps (total reward −1): 8 more than the shortest route (4), "
        "to keep off danger",
        "it never steps on danger",
    ]


def _routes_by_hand(text: str, gamma: float) -> list[tuple[float, float]]:
    """Every route from S to G that never visits a cell twice, as ``(a, b)``: its discounted
    return is ``a + b·d`` under the chapter's table with danger reward d.

    These are all the candidates while every move costs: going round a loop only adds cost.
    """
    grid = [line.split() for line in text.strip().splitlines()]
    n_rows, n_cols = len(grid), len(grid[0])
    found: list[tuple[float, float]] = []

    def walk(cell: tuple[int, int], seen: frozenset[tuple[int, int]], t: int, a: float, b: float):
        for d_row, d_col in MOVES:
            row, col = cell[0] + d_row, cell[1] + d_col
            if not (0 <= row < n_rows and 0 <= col < n_cols) or (row, col) in seen:
                continue
            char, there = grid[row][col], seen | {(row, col)}
            if char == "G":
                found.append((a + gamma**t * 10.0, b))
            elif char == "X":
                walk((row, col), there, t + 1, a, b + gamma**t)
            elif char != "#":
                walk((row, col), there, t + 1, a - gamma**t, b)

    walk((0, 0), frozenset({(0, 0)}), 0, 0.0, 0.0)
    return found


def _tie_by_hand(text: str, gamma: float) -> tuple[float, float]:
    """(the best safe return, d*): a route through danger ties with the best safe one at
    ``(safe − a) / b``, and d* is where the first of them does as d rises."""
    routes = _routes_by_hand(text, gamma)
    safe = max(a for a, b in routes if b == 0)
    return safe, min((safe - a) / b for a, b in routes if b > 0)


GAMMA = 0.9
SAFE_12 = -sum(GAMMA**t for t in range(11)) + 10 * GAMMA**11
"""Twelve moves round the danger: eleven at −1, then +10 (the classroom's and the detour's)."""
TIES = [
    # A danger cell on a route as long as the safe one replaces a move: they tie at −1.
    pytest.param(CLASSROOM, -1.0, id="classroom"),
    pytest.param(CHAPTER_GRID, -1.0, id="chapter"),
    # 4 moves through one danger cell, −1 + 0.9·d − 0.9² + 0.9³·10, against 12 safe ones.
    pytest.param(DETOUR, (SAFE_12 - (-1 - GAMMA**2 + 10 * GAMMA**3)) / GAMMA, id="detour"),
    # 7 moves through row 2, column 2 (−1, d, then −1 four times, +10) against 9 safe ones.
    pytest.param(
        TWO_SHORTCUTS,
        (
            -sum(GAMMA**t for t in range(8))
            + 10 * GAMMA**8
            - (-1 - sum(GAMMA**t for t in range(2, 6)) + 10 * GAMMA**6)
        )
        / GAMMA,
        id="two-shortcuts",
    ),
]


@pytest.mark.parametrize(("text", "by_formula"), TIES)
def test_the_danger_tie_found_by_hand_is_where_the_optimum_leaves_the_safe_route(
    text: str, by_formula: float
) -> None:
    safe, tie = _tie_by_hand(text, GAMMA)
    assert tie == pytest.approx(by_formula, abs=1e-12)
    # The independent solver: V*(start) is the safe optimum up to d*, and more above it.
    assert reference_values(text, GAMMA, danger=tie - 0.5)[(0, 0)] == pytest.approx(safe)
    assert reference_values(text, GAMMA, danger=tie)[(0, 0)] == pytest.approx(safe)
    assert reference_values(text, GAMMA, danger=tie + 0.5)[(0, 0)] > safe + 0.1


@pytest.mark.parametrize(("text", "by_formula"), TIES)
def test_the_danger_reward_of_the_tie_is_exact(text: str, by_formula: float) -> None:
    safe, tie = _tie_by_hand(text, GAMMA)
    # From just above the tie, and from danger −0.25, still a cost (so the robot arrives).
    for danger in (tie + 0.5, -0.25):
        world = load_map_text(text).replace(rewards=Rewards(danger=danger))
        assert danger_for_a_safe_route(world, GAMMA) == pytest.approx(tie, abs=1e-12)
    if text == TWO_SHORTCUTS:
        # At −0.25 the best route is the top row's four danger cells; where its line meets
        # the safe return is not d*: one division from the table's best route is not enough.
        a, b = max(_routes_by_hand(text, GAMMA), key=lambda line: line[0] + line[1] * -0.25)
        assert b == pytest.approx(sum(GAMMA**t for t in range(4)))
        assert (safe - a) / b > tie + 1
    report = check_grid(text, rewards={"danger": tie + 0.5})
    assert report.details["danger_for_a_safe_route"] == pytest.approx(tie, abs=1e-12)


def load_map_text(text: str) -> GridWorld:
    return GridWorld.from_text(text)


def _tie_words(tie: float) -> str:
    """What the finding says of d* (negative here): exactly when two decimals are d*."""
    if round(tie, 2) == pytest.approx(tie, abs=1e-12):
        return (
            f"below danger −{-tie:g} it would take the safe route; at exactly −{-tie:g} a safe "
            "route and a route through danger are equally good (a tie)"
        )
    return (
        "a safe route and a route through danger are equally good (a tie) at danger "
        f"≈ −{-tie:.2f}; below that it would take the safe route"
    )


@pytest.mark.parametrize(("text", "by_formula"), TIES)
def test_at_the_tie_the_finding_says_tie_below_safe_above_through_danger(
    text: str, by_formula: float
) -> None:
    _, tie = _tie_by_hand(text, GAMMA)
    below = check_grid(text, rewards={"danger": tie - 0.5})
    assert not below.details["enters_danger"] and not below.details["danger_tie"]
    assert _messages(below)[-1] == "it never steps on danger"
    at = check_grid(text, rewards={"danger": tie})
    assert at.details["danger_tie"] is True
    assert at.details["danger_for_a_safe_route"] == pytest.approx(tie, abs=1e-12)
    (tied,) = [f for f in at.findings if "tie" in f.message]
    assert tied.level == "advice" and "is exactly the tie" in tied.message
    assert "so the best robot may go either way" in tied.message
    above = check_grid(text, rewards={"danger": tie + 0.5})
    assert above.details["enters_danger"] and not above.details["danger_tie"]
    assert above.findings[-1].level == "advice"
    assert above.findings[-1].message.endswith(_tie_words(tie))


def test_at_a_tie_the_classroom_says_so_whichever_way_the_path_drawn_goes() -> None:
    # Danger −1 costs what a move costs: the path drawn keeps off danger only by tie order.
    report = check_reward_table({"danger": -1})
    assert report.details["steps"] == 12 and not report.details["enters_danger"]
    assert _messages(report) == [
        f"{SHORTEST} (total reward −1)",
        "it may step on danger: your danger reward, −1, is exactly the tie, where a safe route "
        "and a route through danger to the goal are equally good, so the best robot may go "
        "either way (the path drawn keeps off danger); below −1 it would take a safe route",
    ]
    # The detour at its tie: the path drawn is the shorter one, through danger.
    _, tie = _tie_by_hand(DETOUR, GAMMA)
    detour = check_reward_table({"danger": tie}, map_name="detour")
    assert detour.details["steps"] == 4 and detour.details["danger_cells"] == [10]
    assert _messages(detour)[1] == (
        "it may walk through danger: your danger reward is exactly the tie, where a safe route "
        "(12 steps) and a route through danger to the goal are equally good, so the best robot "
        "may go either way (the path drawn goes through danger at row 3, column 1); with any "
        "lower danger reward it would take a safe route"
    )


def test_danger_above_the_tie_on_the_classroom_names_the_tie() -> None:
    report = check_reward_table({"danger": 0})
    assert report.details["danger_cells"] == [34]  # row 5, column 3
    assert _messages(report) == [
        f"{SHORTEST} (total reward 0)",
        "it walks through danger at row 5, column 3 rather than the safe route (12 steps); "
        "below danger −1 it would take the safe route; at exactly −1 a safe route and a route "
        "through danger are equally good (a tie)",
    ]
    assert report.details["danger_for_a_safe_route"] == -1.0


@pytest.mark.parametrize(
    ("goal", "arriving", "elsewhere"),
    [
        # 11 moves at −1, then the goal; never arriving at best goes back and forth at −1.
        (-5.0, -sum(GAMMA**t for t in range(11)) - 5 * GAMMA**11, -1 / (1 - GAMMA)),
        (0.0, -sum(GAMMA**t for t in range(11)), -1 / (1 - GAMMA)),
    ],
)
def test_a_goal_that_pays_nothing_or_less_gets_a_remark_with_what_the_robot_does(
    goal: float, arriving: float, elsewhere: float
) -> None:
    # Quiz question 8: reaching the goal should normally pay a (large) positive reward.
    report = check_reward_table({"goal": goal})
    assert report.passed and report.details["steps"] == 12
    assert report.details["start_value"] == pytest.approx(arriving, abs=1e-12)
    assert reference_values(CLASSROOM, GAMMA, goal=goal)[(0, 0)] == pytest.approx(arriving)
    shown = {-5.0: ("−5", "−8.43", "−10.00"), 0.0: ("0", "−6.86", "−10.00")}[goal]
    assert (f"{arriving:.2f}", f"{elsewhere:.2f}") == tuple(s.replace("−", "-") for s in shown[1:])
    assert _messages(report, "advice") == [
        f"the goal pays {shown[0]}: a robot reaching the goal should normally receive a positive "
        "reward (quiz question 8); here the best robot still reaches it, because anything else "
        f"is worth even less: from the start, arriving is worth {shown[1]} (γ = 0.9) and the "
        f"best it can do without reaching the goal is worth {shown[2]}"
    ]


def test_a_goal_that_costs_too_much_is_never_reached_and_the_remark_says_so() -> None:
    report = check_reward_table({"goal": -20})
    assert not report.passed and report.details["reached_goal"] is False
    assert _messages(report, "advice") == [
        "the goal pays −20: a robot reaching the goal should normally receive a positive reward "
        "(quiz question 8); here the best robot never reaches it"
    ]
    # The cliff's own table pays −1 at the goal (Sutton & Barto): it still gets the remark.
    cliff = check_reward_table(None, map_name="cliff")
    assert cliff.details["steps"] == 13
    arriving = -sum(GAMMA**t for t in range(13))
    assert cliff.details["start_value"] == pytest.approx(arriving, abs=1e-12)
    assert f"arriving is worth −{-arriving:.2f} (γ = 0.9)" in _messages(cliff, "advice")[0]
    assert _messages(check_reward_table({"goal": 0.5}), "advice") == []


def test_the_small_goal_is_a_named_event() -> None:
    settles = check_reward_table({"small_goal": 9}, map_name="two-goals")
    assert settles.details["ending"] == "small_goal" and settles.details["reached_goal"] is False
    assert _messages(settles) == [
        "it reaches the small goal in 2 steps, the shortest route (total reward +8)",
        "it stops at the small goal (g) and never reaches the goal (G)",
    ]
    unused = check_reward_table({"small_goal": 9})
    assert _messages(unused, "advice") == [
        "small_goal plays no part here: the classroom map has no small goal (g)"
    ]


# two-goals: g is 2 moves left (−1, then g), G 4 moves right (−1, −1, −1, then +10), so
# −1 + 0.9·g = −1 − 0.9 − 0.81 + 0.729·10 ties at g = 6.2.
SMALL_GOAL_TIE = (-GAMMA - GAMMA**2 + 10 * GAMMA**3) / GAMMA


def test_a_small_goal_worth_as_much_as_the_goal_is_a_tie() -> None:
    assert round(SMALL_GOAL_TIE, 12) == 6.2
    tie = check_reward_table({"small_goal": SMALL_GOAL_TIE}, map_name="two-goals")
    assert tie.details["goal_tie"] is True and tie.details["ending"] == "small_goal"
    assert _messages(tie)[-1] == (
        "reaching the goal (G) and stopping at the small goal (g) are equally good under your "
        "table (a tie), so the best robot may do either (the path drawn ends at the small goal)"
    )
    below = check_reward_table({"small_goal": SMALL_GOAL_TIE - 0.5}, map_name="two-goals")
    assert below.details["ending"] == "goal" and not below.details["goal_tie"]
    assert _messages(below)[-1] == "it goes for the goal (G) rather than the small goal (g)"
    above = check_reward_table({"small_goal": SMALL_GOAL_TIE + 0.5}, map_name="two-goals")
    assert above.details["ending"] == "small_goal" and not above.details["goal_tie"]
    assert _messages(above)[-1] == "it stops at the small goal (g) and never reaches the goal (G)"


def test_a_grid_with_a_small_goal_says_the_robot_stops_there() -> None:
    # g two moves down the first column; G behind a danger cell at the end of the top row.
    grid = "S . X . G\n. # . # .\ng . . . .\n. # . # .\n. . . . .\n"
    report = check_grid(grid)
    assert report.details["ending"] == "small_goal" and report.details["steps"] == 2
    assert _messages(report)[-3:] == [
        "it reaches the small goal in 2 steps, the shortest route (total reward +1)",
        "it never steps on danger",
        "it stops at the small goal (g) and never reaches the goal (G)",
    ]


def test_on_a_slippery_map_the_finding_is_how_often_it_arrives() -> None:
    # Exact, not sampled: 200,000 simulated episodes of the same policy gave 72.8 %.
    report = check_reward_table(None, map_name="slippery")
    assert report.passed and report.details["arrival_chance"] == pytest.approx(0.7298, abs=1e-3)
    assert _messages(report) == [
        "its moves may slip, so the path drawn is only what it aims for: its best moves reach "
        "the goal 73% of the time within 100 steps"
    ]


def test_gamma_one_with_a_reward_per_move_has_no_best_robot() -> None:
    report = check_reward_table({"step": 1}, gamma=1.0)
    assert not report.passed and report.drawing == ""
    assert _messages(report)[0].startswith(
        "there is no best robot to show: value iteration did not converge"
    )


def test_an_unknown_event_is_refused_by_name() -> None:
    with pytest.raises(ConfigError) as error:
        check_reward_table({"gaol": 10})
    assert str(error.value) == (
        "unknown event 'gaol'; a reward table names goal, step, wall, danger, small_goal"
    )


def test_grid_design_report_and_optimal_path(tmp_path: Path) -> None:
    path = tmp_path / "grid.txt"
    path.write_text(CHAPTER_GRID, encoding="utf-8")
    report = check_grid(path)
    assert report.passed and _levels(report) == ["ok"] * 4
    assert [f.about for f in report.findings] == ["map", "map", "", ""]
    assert report.findings[1].message == "3 danger cells"
    assert (report.details["steps"], report.details["total_reward"]) == (8, 3.0)
    assert report.details["path"] == [0, 1, 2, 3, 4, 9, 14, 19, 24]
    assert report.drawing.splitlines()[-1].split()[-1] == "🏁"


def test_a_grid_gets_the_same_reward_table_findings_as_activity_1() -> None:
    # Activity 2 used to give only a path verdict; now the table is checked by the same code.
    grid = check_grid(CHAPTER_GRID, rewards={"danger": 5})
    table = check_reward_table({"danger": 5}, map_name="chapter")
    robot = [f for f in grid.findings if f.about != "map"]
    assert robot == table.findings
    assert _messages(grid, "problem") == [
        "it never arrives: it steps into danger at row 2, column 3 over and over, on purpose, "
        "+4 each time; under your table that is worth more to it than reaching the goal 8 moves "
        "away"
    ]
    assert grid.details["rewards"]["danger"] == 5.0 and grid.details["given"] == ["danger"]


def test_grid_that_breaks_a_rule_is_reported_with_the_parser_message() -> None:
    report = check_grid("S . .\n. . G\n. .\n")
    assert not report.passed and report.drawing == ""
    assert report.findings[0].message == (
        "row 3 has 2 cells but row 1 has 3; every row needs the same number of cells"
    )


def test_grid_other_than_five_by_five_without_danger_gets_advice() -> None:
    report = check_grid("S . G\n")
    assert report.passed
    assert _messages(report, "advice") == [
        "the map is 1 × 3; the activity asks for 5 × 5",
        "there is no danger cell; the activity asks for some (mark them 'X')",
    ]


def test_missing_grid_file_is_a_config_error(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read the grid file"):
        check_grid(tmp_path / "nope.txt")


def test_q_table_of_zeros_passes() -> None:
    report = check_q_table(np.zeros((6, 4)))
    assert report.passed and _levels(report) == ["ok", "ok", "ok"]
    assert report.findings[2].message == "every value starts at zero: the robot knows nothing yet"


@pytest.mark.parametrize(
    ("table", "start"),
    [
        (np.full((6, 4), 5.0), "every value starts at +5: if that is more than any action really "
         "earns, these are optimistic initial values; every action the robot tries disappoints "
         "it, so it tries the others too, which encourages exploration early on (Sutton & Barto "
         "§2.6). Python's train(..., q_init=5) starts the same way"),
        (np.full((6, 4), -2.0), "every value starts at -2: if that is less than the actions "
         "really earn, the first action that pays more looks better than all untried ones, so a "
         "greedy robot keeps repeating it and explores less. Python's train(..., q_init=-2) "
         "starts the same way"),
        (np.eye(6, 4), "the values start unequal, from +0 to +1: the robot starts with "
         "preferences, and until it learns, a greedy robot picks each row's largest value (in "
         "state 0: up); learning moves every value toward what the action really earns"),
    ],
)  # fmt: skip
def test_any_finite_q_table_start_passes_and_is_explained(table: np.ndarray, start: str) -> None:
    # The chapter: "Initially, values can start at zero" (can, not must).
    report = check_q_table(table)
    assert report.passed and _levels(report) == ["ok", "ok", "ok"]
    assert report.findings[2].message == start


@pytest.mark.parametrize(
    ("table", "message"),
    [
        (np.zeros((4, 6)), "wrong way round"),
        (np.zeros((5, 2)), "shape (5, 2)"),
        (np.array([["a"] * 4] * 6), "not real numbers"),
        (np.full((6, 4), np.nan), "24 values are not finite (nan or inf)"),
        (np.where(np.eye(6, 4) > 0, np.inf, 0.0), "4 values are not finite"),
    ],
)
def test_q_table_problems(table: np.ndarray, message: str) -> None:
    report = check_q_table(table)
    assert not report.passed
    assert any(message in f.message for f in report.findings if f.level == "problem")


def test_integer_q_table_gets_advice() -> None:
    report = check_q_table(np.zeros((6, 4), dtype=np.int64))
    assert report.passed
    assert "cut an update like 1.45 down to 1" in report.findings[1].message


def test_load_table_reads_data_and_refuses_pickles(tmp_path: Path) -> None:
    np.save(tmp_path / "q.npy", np.zeros((6, 4)))
    assert load_table(tmp_path / "q.npy").shape == (6, 4)
    np.savetxt(tmp_path / "q.csv", np.zeros((6, 4)), delimiter=",")
    assert load_table(tmp_path / "q.csv").shape == (6, 4)
    np.save(tmp_path / "evil.npy", np.array([{"x": 1}], dtype=object), allow_pickle=True)
    with pytest.raises(ConfigError, match=r"cannot read .* as an array"):
        load_table(tmp_path / "evil.npy")
    (tmp_path / "q.py").write_text("import os", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"neither \.npy nor \.csv/\.txt"):
        load_table(tmp_path / "q.py")


def test_report_json_shape() -> None:
    data = check_q_table(np.zeros((6, 4))).to_dict()
    assert json.loads(json.dumps(data))["shape"] == [6, 4] and data["passed"] is True


def test_a_reward_table_is_tried_on_the_line_map_and_its_path_drawn() -> None:
    report = check_reward_table(Rewards(), map_name="line")
    assert report.passed and report.details["path"] == [0, 1, 2, 3, 4]
    assert report.drawing == "→  →  →  →  🏁\n0  1  2  3  4 \n"
    assert _messages(report) == [
        "it reaches the goal in 4 steps, the shortest route (total reward +7)"
    ]


def test_a_partial_table_keeps_the_maps_own_defaults() -> None:
    # The line's own wall penalty is the chapter's −1 (8.13), the cliff's goal −1.
    assert check_reward_table({"goal": 5}, map_name="line").details["rewards"]["wall"] == -1.0
    cliff = check_reward_table({"danger": -50}, map_name="cliff").details["rewards"]
    assert (cliff["goal"], cliff["danger"]) == (-1.0, -50.0)
