"""The activity checkers: what they accept, what they flag, and the advice they give."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rewardlab.envs.rewards import Rewards
from rewardlab.errors import ConfigError
from rewardlab.lessons.activities import check_grid, check_q_table, check_reward_table, load_table

CHAPTER_GRID = "S . . . .\n. . X . .\n. X . . .\n. . . X .\n. . . . G\n"


def _levels(report: object) -> list[str]:
    return [f.level for f in report.findings]  # type: ignore[attr-defined]


def test_the_chapter_table_passes_on_the_classroom() -> None:
    report = check_reward_table(Rewards())
    assert report.passed and _levels(report) == ["ok"] * 5
    # Door (0, 0) to charging station (5, 7): 7 moves right, 5 down, 11 × −1 + 10.
    assert (report.details["steps"], report.details["total_reward"]) == (12, -1.0)
    assert report.details["reached_goal"] and not report.details["enters_danger"]
    assert report.drawing.splitlines()[0].split() == ["→"] * 7 + ["↓"]


def test_a_reward_per_move_is_a_problem_and_the_robot_never_arrives() -> None:
    report = check_reward_table({"goal": 10, "step": 1, "wall": -5, "danger": -10})
    assert not report.passed
    problems = [f.message for f in report.findings if f.level == "problem"]
    assert len(problems) == 2
    assert "wandering forever" in problems[0]
    assert "goes round in circles" in problems[1]
    assert report.details["reached_goal"] is False


@pytest.mark.parametrize(
    ("changes", "advice"),
    [
        ({"wall": -1.0}, "bumping is as good as moving"),
        ({"danger": -2.0}, "milder than a wall"),
        ({"step": 0.0}, "costs nothing"),
        ({"goal": 2.0, "danger": -10.0}, "small next to the danger penalty"),
    ],
)
def test_questionable_orders_get_advice_not_failure(changes: dict[str, float], advice: str) -> None:
    report = check_reward_table(Rewards(**changes))
    assert report.passed
    assert [f.message for f in report.findings if f.level == "advice" and advice in f.message]


def test_whether_the_best_route_crosses_danger_depends_on_gamma() -> None:
    # detour: 4 moves straight through one danger cell, or 12 moves round the wall of it.
    short_sighted = check_reward_table(Rewards(), map_name="detour", gamma=0.9)
    assert short_sighted.details["enters_danger"] and short_sighted.details["steps"] == 4
    assert any("crosses danger" in f.message for f in short_sighted.findings)
    patient = check_reward_table(Rewards(), map_name="detour", gamma=0.99)
    assert not patient.details["enters_danger"] and patient.details["steps"] == 12
    assert not any(f.level == "advice" for f in patient.findings)


def test_wrong_signs_are_problems() -> None:
    report = check_reward_table(Rewards(goal=-10.0, wall=1.0, danger=0.0))
    messages = [f.message for f in report.findings if f.level == "problem"]
    assert any("must be positive" in m for m in messages)
    assert any("invalid moves need a penalty" in m for m in messages)
    assert any("needs a large penalty" in m for m in messages)


def test_grid_design_report_and_optimal_path(tmp_path: Path) -> None:
    path = tmp_path / "grid.txt"
    path.write_text(CHAPTER_GRID, encoding="utf-8")
    report = check_grid(path)
    assert report.passed and _levels(report) == ["ok", "ok", "ok"]
    assert report.findings[1].message == "3 danger cells"
    assert (report.details["steps"], report.details["total_reward"]) == (8, 3.0)
    assert report.details["path"] == [0, 1, 2, 3, 4, 9, 14, 19, 24]
    assert report.drawing.splitlines()[-1].split()[-1] == "🏁"


def test_grid_that_breaks_a_rule_is_reported_with_the_parser_message() -> None:
    report = check_grid("S . .\n. . G\n. .\n")
    assert not report.passed and report.drawing == ""
    assert report.findings[0].message == (
        "row 3 has 2 cells but row 1 has 3; every row needs the same number of cells"
    )


def test_grid_other_than_five_by_five_without_danger_gets_advice() -> None:
    report = check_grid("S . G\n")
    assert report.passed
    advice = [f.message for f in report.findings if f.level == "advice"]
    assert advice == [
        "the map is 1 × 3; the activity asks for 5 × 5",
        "there is no danger cell; the activity asks for some (mark them 'X')",
    ]


def test_missing_grid_file_is_a_config_error(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read the grid file"):
        check_grid(tmp_path / "nope.txt")


def test_q_table_of_zeros_passes() -> None:
    report = check_q_table(np.zeros((6, 4)))
    assert report.passed and _levels(report) == ["ok", "ok", "ok"]


@pytest.mark.parametrize(
    ("table", "message"),
    [
        (np.zeros((4, 6)), "wrong way round"),
        (np.zeros((5, 2)), "shape (5, 2)"),
        (np.ones((6, 4)), "24 values are not zero"),
        (np.eye(6, 4), "4 values are not zero"),
        (np.array([["a"] * 4] * 6), "not real numbers"),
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
    assert report.findings[-1].message == (
        "the best robot on the line map reaches the goal in 4 steps (total reward +7)"
    )
