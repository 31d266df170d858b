"""`rewardlab activity N [FILE]`: exit codes, the printed report and --json."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from .conftest import Run

CHAPTER_GRID = "S . . . .\n. . X . .\n. X . . .\n. . . X .\n. . . . G\n"


def _row(out: str, event: str) -> list[str]:
    """The cells of the reward table's row for ``event``."""
    line = next(line for line in out.splitlines() if line.startswith(f"│ {event} "))
    return [cell.strip() for cell in line.strip("│").split("│")]


def test_activity_1_with_the_chapter_rewards_passes(run: Run) -> None:
    code, out, err = run(
        "activity", "1", "--goal", "10", "--step", "-1", "--wall", "-5", "--danger", "-10"
    )
    assert (code, err) == (0, "")
    assert " ✔ it reaches the goal in 12 steps, the shortest route (total reward −1)" in out
    assert _row(out, "danger") == ["danger", "steps on danger (X)", "−10", "--danger"]
    assert out.rstrip().endswith("passed")


def test_activity_1_goal_4_arrives_in_12_steps_and_warns_of_nothing(run: Run) -> None:
    code, out, err = run("activity", "1", "--goal", "4")
    assert (code, err) == (0, "")
    assert "staying safe" not in out and " ! " not in out
    assert " ✔ it reaches the goal in 12 steps, the shortest route (total reward −7)" in out
    assert _row(out, "goal") == ["goal", "reaches the goal (G)", "+4", "--goal"]
    assert _row(out, "step") == ["step", "moves to a normal cell", "−1", "default"]
    assert "What the best robot does under this table (value iteration, γ = 0.9):" in out


def test_activity_1_reads_a_reward_table_file(run: Run, tmp_path: Path) -> None:
    mine = tmp_path / "my-rewards.json"
    mine.write_text('{"goal": 10, "step": -1, "wall": 0, "danger": -10}', encoding="utf-8")
    code, out, err = run("activity", "1", "--table", str(mine))
    assert (code, err) == (1, "")
    assert _row(out, "wall") == ["wall", "bumps into a wall or the edge", "0", "my-rewards.json"]
    assert (
        " ✘ it never arrives: it bumps into the edge of the map (↑) at row 1, column 1 over and "
        "over, on purpose, 0 each time; under your table that is worth more to it than reaching "
        "the goal 12 moves away"
    ) in out
    assert out.rstrip().endswith("not yet: fix the ✘ lines")


def test_activity_1_options_override_the_table_file(run: Run, tmp_path: Path) -> None:
    mine = tmp_path / "mine.csv"
    mine.write_text("event,reward,reason\ngoal,10,arrive\nwall,0,free bumps\n", encoding="utf-8")
    code, out, _ = run("activity", "1", "--table", str(mine), "--wall", "-3", "--json")
    report = json.loads(out)
    assert code == 0 and report["passed"] is True and report["steps"] == 12
    assert report["rewards"]["wall"] == -3.0
    assert report["sources"] == {"goal": "mine.csv", "wall": "--wall"}
    assert report["defaults_used"] == ["step", "danger"]


@pytest.mark.parametrize(
    ("name", "text", "error"),
    [
        (
            "t.json",
            '{"goal": 10, "charging": 5}',
            "t.json: unknown event 'charging'; a reward table names goal, step, wall, danger, "
            "small_goal",
        ),
        (
            "t.csv",
            "goal,lots\n",
            "t.csv line 1: the reward for 'goal' must be a number, got 'lots'",
        ),
    ],
)
def test_activity_1_bad_table_file_is_one_line_and_exit_2(
    run: Run, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str, text: str, error: str
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / name).write_text(text, encoding="utf-8")
    assert run("activity", "1", "--table", name) == (2, "", f"error: {error}\n")


def test_activity_1_with_a_reward_per_move_fails_with_exit_1(run: Run) -> None:
    code, out, _ = run("activity", "1", "--step", "2", "--json")
    report = json.loads(out)
    assert code == 1 and report["passed"] is False
    assert report["rewards"]["step"] == 2.0 and report["reached_goal"] is False
    assert report["findings"][0]["message"].startswith("it never arrives: it goes back and forth")


def test_activity_2_draws_the_path_of_a_map_file(run: Run, tmp_path: Path) -> None:
    grid = tmp_path / "mine.txt"
    grid.write_text(CHAPTER_GRID, encoding="utf-8")
    code, out, _ = run("activity", "2", str(grid))
    assert code == 0
    assert "it reaches the goal in 8 steps, the shortest route (total reward +3)" in out
    assert "→  →  →  →  ↓" in out


def test_activity_2_checks_the_reward_table_too(run: Run, tmp_path: Path) -> None:
    grid = tmp_path / "mine.txt"
    grid.write_text(CHAPTER_GRID, encoding="utf-8")
    code, out, _ = run("activity", "2", str(grid), "--danger", "5")
    assert code == 1
    assert _row(out, "danger") == ["danger", "steps on danger (X)", "+5", "--danger"]
    assert (
        " ✘ it never arrives: it steps into danger at row 2, column 3 over and over, on purpose, "
        "+4 each time; under your table that is worth more to it than reaching the goal 8 moves "
        "away"
    ) in out
    # The map's own checks come first, then the table and what the robot does with it.
    lines = out.splitlines()
    assert lines[1:3] == [
        " ✔ the map follows the rules: rectangular, one start, a reachable goal",
        " ✔ 3 danger cells",
    ]
    table = tmp_path / "safe.toml"
    table.write_text("danger = -20\n", encoding="utf-8")
    code, out, _ = run("activity", "2", str(grid), "--table", str(table), "--json")
    assert code == 0 and json.loads(out)["rewards"]["danger"] == -20.0


@pytest.mark.parametrize("map_name", ["classroom", "chapter"])
def test_activity_1_at_danger_minus_1_is_a_tie_on_both_maps(run: Run, map_name: str) -> None:
    # −1 a danger cell is what −1 a move costs, and on both maps a route through danger is
    # as short as the safe one: the tie is where they are equally good (tests/lessons).
    code, out, err = run("activity", "1", "--map", map_name, "--danger", "-1")
    assert (code, err) == (0, "")
    assert (
        " ! it may step on danger: your danger reward, −1, is exactly the tie, where a safe route "
        "and a route through danger to the goal are equally good, so the best robot may go "
        "either way (the path drawn keeps off danger); below −1 it would take a safe route"
    ) in out
    assert "it never steps on danger" not in out
    code, out, _ = run("activity", "1", "--map", map_name, "--danger", "-1.5")
    assert code == 0 and " ✔ it never steps on danger" in out and "tie" not in out
    code, out, _ = run("activity", "1", "--map", map_name, "--danger", "-0.5", "--json")
    report = json.loads(out)
    assert report["enters_danger"] is True and report["danger_tie"] is False
    assert report["danger_for_a_safe_route"] == -1.0
    assert report["findings"][-1]["message"].endswith(
        "below danger −1 it would take the safe route; at exactly −1 a safe route and a route "
        "through danger are equally good (a tie)"
    )


def test_activity_1_danger_0_names_the_tie_at_minus_1(run: Run) -> None:
    code, out, _ = run("activity", "1", "--danger", "0")
    assert code == 0
    assert (
        " ! it walks through danger at row 5, column 3 rather than the safe route (12 steps); "
        "below danger −1 it would take the safe route; at exactly −1 a safe route and a route "
        "through danger are equally good (a tie)"
    ) in out
    assert "−1 or lower" not in out


def test_activity_1_goal_minus_5_gets_a_remark_and_still_passes(run: Run) -> None:
    code, out, _ = run("activity", "1", "--goal", "-5")
    assert code == 0 and out.rstrip().endswith("passed")
    # −(1 + 0.9 + … + 0.9¹⁰) − 5·0.9¹¹ = −8.43; back and forth for ever, −1/(1 − 0.9) = −10.
    assert (
        " ! the goal pays −5: a robot reaching the goal should normally receive a positive "
        "reward (quiz question 8); here the best robot still reaches it, because anything else "
        "is worth even less: from the start, arriving is worth −8.43 (γ = 0.9) and the best it "
        "can do without reaching the goal is worth −10.00"
    ) in out


def test_activity_2_with_a_small_goal_says_it_stops_there(run: Run, tmp_path: Path) -> None:
    grid = tmp_path / "two.txt"
    grid.write_text("S . X . G\n. # . # .\ng . . . .\n. # . # .\n. . . . .\n", encoding="utf-8")
    code, out, _ = run("activity", "2", str(grid))
    assert code == 0
    assert " ✔ it reaches the small goal in 2 steps, the shortest route (total reward +1)" in out
    assert " ! it stops at the small goal (g) and never reaches the goal (G)" in out
    code, out, _ = run("activity", "2", str(grid), "--json")
    report = json.loads(out)
    assert (report["ending"], report["reached_goal"], report["steps"]) == ("small_goal", False, 2)


def test_activity_2_broken_map_exits_1_with_the_rule(run: Run, tmp_path: Path) -> None:
    grid = tmp_path / "bad.txt"
    grid.write_text("S . Q\n. . G\n", encoding="utf-8")
    code, out, _ = run("activity", "2", str(grid), "--json")
    assert code == 1
    assert json.loads(out)["findings"][0]["message"].startswith("row 1, column 3: found 'Q'")
    code, out, _ = run("activity", "2", str(grid))
    assert "Your reward table is tried once the map follows the rules." in out


def test_activity_3_checks_a_saved_table(run: Run, tmp_path: Path) -> None:
    np.save(tmp_path / "good.npy", np.zeros((6, 4)))
    np.save(tmp_path / "flipped.npy", np.zeros((4, 6)))
    assert run("activity", "3", str(tmp_path / "good.npy"))[0] == 0
    code, out, _ = run("activity", "3", str(tmp_path / "flipped.npy"))
    assert code == 1 and "wrong way round" in out


def test_activity_3_accepts_an_optimistic_start(run: Run, tmp_path: Path) -> None:
    np.save(tmp_path / "optimistic.npy", np.full((6, 4), 5.0))
    code, out, _ = run("activity", "3", str(tmp_path / "optimistic.npy"))
    assert code == 0 and out.rstrip().endswith("passed")
    assert " ✔ every value starts at +5: if that is more than any action really earns" in out
    assert "encourages exploration early on (Sutton & Barto §2.6)" in out


@pytest.mark.parametrize(
    ("args", "error"),
    [
        (
            ("3", "q.npy", "--goal", "3"),
            "--goal does not apply to activity 3; it takes FILE and --json",
        ),
        (
            ("3", "q.npy", "--gamma", "0.5"),
            "--gamma does not apply to activity 3; it takes FILE and --json",
        ),
        (
            ("1", "my-rewards.json"),
            "FILE does not apply to activity 1; it takes --table, --goal, --step, --wall, "
            "--danger, --small-goal, --map, --gamma and --json; give a reward table file with "
            "--table FILE",
        ),
        (
            ("2", "grid.txt", "--map", "chapter"),
            "--map does not apply to activity 2; it takes FILE, --table, --goal, --step, --wall, "
            "--danger, --small-goal, --gamma and --json",
        ),
        (("4", "--step", "-1"), "--step does not apply to activity 4; it takes only --json"),
    ],
)
def test_options_an_activity_does_not_use_are_refused_by_name(
    run: Run, args: tuple[str, ...], error: str
) -> None:
    assert run("activity", *args) == (2, "", f"error: {error}\n")


def test_activity_usage_errors_exit_2_with_one_line(run: Run) -> None:
    code, out, err = run("activity", "3")
    assert (code, out) == (2, "")
    assert err == (
        "error: activity 3 checks a file: rewardlab activity 3 FILE "
        "(your Q-table saved with np.save)\n"
    )


@pytest.mark.parametrize("number", ["5", "0"])
def test_no_such_activity_points_to_the_mini_project(run: Run, number: str) -> None:
    assert run("activity", number) == (
        2,
        "",
        f"error: there is no activity {number}; the chapter has activities 1 to 4, and the mini "
        "project, the Robot Path Learner, is `rewardlab path`\n",
    )


def test_activity_4_points_to_the_experiments(run: Run) -> None:
    code, out, _ = run("activity", "4", "--json")
    assert code == 0 and "rewardlab experiment no-exploration" in json.loads(out)["text"]


def test_activity_1_without_values_says_it_checked_the_default_table(run: Run) -> None:
    code, out, err = run("activity", "1")
    assert (code, err) == (0, "")
    lines = out.splitlines()
    assert lines[:2] == [
        "Activity 1: Reward table on the classroom map",
        "No values given, so this checks the chapter's default table (goal +10, step −1, "
        "wall −5, danger −10). Give your own: rewardlab activity 1 --table my-rewards.json, or "
        "e.g. --goal 20 --step -1 --wall -3 --danger -15",
    ]
    assert lines[-1] == "passed (the default table, not yours)"


def test_activity_1_names_the_values_left_at_their_default(run: Run) -> None:
    code, out, _ = run("activity", "1", "--goal", "5", "--danger", "-20")
    assert code == 0
    assert _row(out, "wall") == ["wall", "bumps into a wall or the edge", "−5", "default"]
    assert _row(out, "danger")[2:] == ["−20", "--danger"]
    assert out.rstrip().endswith("\npassed")
    code, out, _ = run("activity", "1", "--goal", "5", "--json")
    assert json.loads(out)["defaults_used"] == ["step", "wall", "danger"]


def test_activity_help_documents_the_table_file(run: Run) -> None:
    code, out, _ = run("activity", "--help")
    flat = " ".join(out.replace("│", " ").split())
    assert code == 0
    assert "--table" in flat and ".toml" in flat and ".csv" in flat
    assert "Events: goal, step, wall, danger, small_goal" in flat
    assert "Robot Path Learner, is rewardlab path" in flat
