"""`rewardlab activity N [FILE]`: exit codes, the printed report and --json."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .conftest import Run


def test_activity_1_with_the_chapter_rewards_passes(run: Run) -> None:
    code, out, err = run(
        "activity", "1", "--goal", "10", "--step", "-1", "--wall", "-5", "--danger", "-10"
    )
    assert (code, err) == (0, "")
    assert "reaches the goal in 12 steps (total reward -1)" in out
    assert out.rstrip().endswith("passed")


def test_activity_1_with_a_reward_per_move_fails_with_exit_1(run: Run) -> None:
    code, out, _ = run("activity", "1", "--step", "1", "--json")
    report = json.loads(out)
    assert code == 1 and report["passed"] is False
    assert report["rewards"]["step"] == 1.0 and report["reached_goal"] is False


def test_activity_2_draws_the_path_of_a_map_file(run: Run, tmp_path: Path) -> None:
    grid = tmp_path / "mine.txt"
    grid.write_text("S . . . .\n. . X . .\n. X . . .\n. . . X .\n. . . . G\n", encoding="utf-8")
    code, out, _ = run("activity", "2", str(grid))
    assert code == 0
    assert "reaches the goal in 8 steps (total reward +3)" in out
    assert "→  →  →  →  ↓" in out


def test_activity_2_broken_map_exits_1_with_the_rule(run: Run, tmp_path: Path) -> None:
    grid = tmp_path / "bad.txt"
    grid.write_text("S . Q\n. . G\n", encoding="utf-8")
    code, out, _ = run("activity", "2", str(grid), "--json")
    assert code == 1
    assert json.loads(out)["findings"][0]["message"].startswith("row 1, column 3: found 'Q'")


def test_activity_3_checks_a_saved_table(run: Run, tmp_path: Path) -> None:
    np.save(tmp_path / "good.npy", np.zeros((6, 4)))
    np.save(tmp_path / "flipped.npy", np.zeros((4, 6)))
    assert run("activity", "3", str(tmp_path / "good.npy"))[0] == 0
    code, out, _ = run("activity", "3", str(tmp_path / "flipped.npy"))
    assert code == 1 and "wrong way round" in out


def test_activity_usage_errors_exit_2_with_one_line(run: Run) -> None:
    code, out, err = run("activity", "3")
    assert (code, out) == (2, "")
    assert err == (
        "error: activity 3 checks a file: rewardlab activity 3 FILE "
        "(your Q-table saved with np.save)\n"
    )
    code, _, err = run("activity", "9")
    assert code == 2 and "there is no activity 9" in err


def test_activity_4_points_to_the_experiments(run: Run) -> None:
    code, out, _ = run("activity", "4", "--json")
    assert code == 0 and "rewardlab experiment no-exploration" in json.loads(out)["text"]


def test_activity_1_without_values_says_it_checked_the_default_table(run: Run) -> None:
    code, out, err = run("activity", "1")
    assert (code, err) == (0, "")
    lines = out.splitlines()
    assert lines[1] == (
        "No values given, so this checks the chapter's default table (goal +10, step -1, "
        "wall -5, danger -10). Give your own, e.g.: rewardlab activity 1 --goal 20 --step -1 "
        "--wall -3 --danger -15"
    )
    assert lines[-1] == "passed (the chapter's default table, not yours)"


def test_activity_1_names_the_values_left_at_their_default(run: Run) -> None:
    code, out, _ = run("activity", "1", "--goal", "5", "--danger", "-20")
    assert code == 0
    assert out.splitlines()[1] == (
        "Not given (--step --wall), so the chapter's defaults are used: step -1, wall -5."
    )
    assert out.rstrip().endswith("\npassed")
    code, out, _ = run("activity", "1", "--goal", "5", "--json")
    assert json.loads(out)["defaults_used"] == ["step", "wall", "danger"]
