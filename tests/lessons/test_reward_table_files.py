"""Activity 1's reward table as a learner's own file: .json, .toml or .csv, nothing run."""

from __future__ import annotations

from pathlib import Path

import pytest

from rewardlab.errors import ConfigError
from rewardlab.lessons.activities import check_reward_table, load_reward_table

CHAPTER = {"goal": 10.0, "step": -1.0, "wall": -5.0, "danger": -10.0}
ALLOWED = "a reward table names goal, step, wall, danger, small_goal"


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("name", "text"),
    [
        ("t.json", '{"goal": 10, "step": -1, "wall": -5, "danger": -10}'),
        ("t.toml", "goal = 10\nstep = -1\nwall = -5.0\ndanger = -10 # the wet floor\n"),
        (
            "t.csv",
            "event,reward,reason\n"
            "# the chapter's table (8.5)\n"
            "goal,+10,Desired final outcome\n"
            "step,-1,Encourages shorter path\n"
            "\n"
            "wall,-5,Discourages invalid movement\n"
            'danger,-10,"Strongly discourages unsafe action, like the wet floor"\n',
        ),
    ],
)
def test_the_chapters_table_reads_the_same_in_every_format(
    tmp_path: Path, name: str, text: str
) -> None:
    assert load_reward_table(_write(tmp_path, name, text)) == CHAPTER


def test_a_table_file_is_checked_like_the_options(tmp_path: Path) -> None:
    values = load_reward_table(_write(tmp_path, "mine.json", '{"goal": 4, "small_goal": 1}'))
    report = check_reward_table(values)
    assert report.details["rewards"]["goal"] == 4.0 and report.details["steps"] == 12
    assert report.details["defaults_used"] == ["step", "wall", "danger"]


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("t.json", '{"gaol": 10}', f"t.json: unknown event 'gaol'; {ALLOWED}"),
        ("t.json", '{"closer": 1}', f"t.json: unknown event 'closer'; {ALLOWED}"),
        (
            "t.json",
            '{"goal": 10,}',
            "t.json is not valid JSON: Expecting property name enclosed in double quotes: "
            "line 1 column 13 (char 12)",
        ),
        (
            "t.json",
            "[10, -1]",
            't.json must hold one JSON object such as {"goal": 10, "step": -1}',
        ),
        (
            "t.json",
            '{"goal": "ten"}',
            "t.json: the reward for 'goal' must be a number, got 'ten'",
        ),
        ("t.json", '{"goal": true}', "t.json: the reward for 'goal' must be a number, got True"),
        (
            "t.json",
            '{"goal": NaN}',
            "t.json: the reward for 'goal' must be a finite number, got nan",
        ),
        ("t.json", '{"goal": 1, "goal": 2}', "t.json: 'goal' is given twice"),
        ("t.json", "{}", "t.json names no rewards; give at least one of goal, step, wall, "
         "danger, small_goal"),
        ("t.toml", "goal = \n", "t.toml is not valid TOML: Invalid value (at line 1, column 8)"),
        ("t.toml", "[rewards]\ngoal = 10\n", f"t.toml: unknown event 'rewards'; {ALLOWED}"),
        ("t.csv", "event,reward\ngoal,ten\n", "t.csv line 2: the reward for 'goal' must be a "
         "number, got 'ten'"),
        ("t.csv", "goal\n", "t.csv line 1: expected event,reward[,reason], got 'goal'"),
        ("t.csv", "goal,10\nwet floor,-10\n",
         f"t.csv line 2: unknown event 'wet floor'; {ALLOWED}"),
        ("t.csv", "step,-1\nstep,-2\n", "t.csv line 2: 'step' is given twice"),
        ("t.yaml", "goal: 10\n", 't.yaml: a reward table is a .json, .toml or .csv file, e.g. '
         'my-rewards.json holding {"goal": 10, "step": -1}'),
    ],
)  # fmt: skip
def test_a_bad_table_file_gives_one_line_naming_the_problem(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str, text: str, message: str
) -> None:
    monkeypatch.chdir(tmp_path)
    _write(tmp_path, name, text)
    with pytest.raises(ConfigError) as error:
        load_reward_table(Path(name))
    assert str(error.value) == message and "\n" not in message


def test_a_missing_table_file_is_named(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError) as error:
        load_reward_table(Path("nope.json"))
    assert str(error.value) == "cannot read the reward table 'nope.json': No such file or directory"
