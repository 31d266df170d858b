"""`rewardlab play` driven with real key presses in a pseudo-terminal."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from rewardlab.cli.play import PlaySession, parse_keys
from rewardlab.envs.maps import load_map

from .conftest import Run, Terminal

RIGHT, LEFT, UP, DOWN = "\x1b[C", "\x1b[D", "\x1b[A", "\x1b[B"


FOOTER = "r reset · q quit"


def _frame(term: Terminal, end: int) -> str:
    """The whole frame drawn around offset ``end``: from its title to its key help."""
    stop = term.wait_for(FOOTER, after=end)  # first: waiting replaces term.text
    start = term.text.rindex("rewardlab play", 0, end)
    return term.text[start:stop]


def test_arrow_keys_drive_the_robot_and_keep_score(terminal: Callable[..., Terminal]) -> None:
    term = terminal("play", "--map", "chapter")
    end = term.wait_for("Message: Start moving the robot.")
    assert "Current Reward: 0    Total Reward: 0    Steps: 0" in _frame(term, end)

    mark = len(term.text)
    term.send(RIGHT)
    end = term.wait_for("Steps: 1", after=mark)
    assert "Current Reward: -1    Total Reward: -1" in _frame(term, end)

    mark = len(term.text)
    term.send("w")  # up from the top row: the edge
    end = term.wait_for("hit the wall: -5", after=mark)
    frame = _frame(term, end)
    assert "Current Reward: -5    Total Reward: -6    Steps: 2" in frame
    assert "2 up    -5" in frame

    mark = len(term.text)
    term.send(RIGHT * 3 + DOWN * 3 + "s")  # along the top, then down the right side
    end = term.wait_for("Goal reached!", after=mark)
    frame = _frame(term, end)
    assert "Current Reward: 10    Total Reward: -2    Steps: 9" in frame
    assert "reached the goal: +10" in frame

    mark = len(term.text)
    term.send(LEFT)
    end = term.wait_for("The episode is over: press r to play again", after=mark)
    assert "Total Reward: -2    Steps: 9" in _frame(term, end)

    mark = len(term.text)
    term.send("r")
    end = term.wait_for("New episode", after=mark)
    assert "Current Reward: 0    Total Reward: 0    Steps: 0" in _frame(term, end)

    term.send("q")
    assert term.finish() == 0


def test_danger_costs_ten_and_the_robot_carries_on(terminal: Callable[..., Terminal]) -> None:
    term = terminal("play", "--map", "chapter")
    term.wait_for("Start moving the robot.")
    mark = len(term.text)
    term.send("ddsa")  # (0,2) then down into the danger cell at (1,2), then left
    end = term.wait_for("Steps: 4", after=mark)
    frame = _frame(term, end)
    assert "Total Reward: -13" in frame
    assert "3 down  -10" in frame
    term.send("q")
    assert term.finish() == 0


def test_line_world_refuses_up_and_down(terminal: Callable[..., Terminal]) -> None:
    term = terminal("play", "--map", "line")
    term.wait_for("Start moving the robot.")
    mark = len(term.text)
    term.send(UP)
    end = term.wait_for("only moves left and right", after=mark)
    assert "Steps: 0" in _frame(term, end)
    term.send("\x04")  # Ctrl-D quits too
    assert term.finish() == 0


def test_ctrl_c_aborts_with_the_usual_status(terminal: Callable[..., Terminal]) -> None:
    term = terminal("play")
    term.wait_for(FOOTER)
    term.send("\x03")
    assert term.finish() == 130


@pytest.mark.parametrize(
    ("typed", "keys", "rest"),
    [
        ("\x1b[A\x1b[C\x1b[B\x1b[D", ["up", "right", "down", "left"], ""),
        ("\x1bOA\x1bOD", ["up", "left"], ""),
        ("wasdRQ", ["up", "left", "down", "right", "reset", "quit"], ""),
        ("x\x1b[Zd", ["right"], ""),
        ("d\x1b[", ["right"], "\x1b["),
        ("\x1b", [], "\x1b"),
    ],
)
def test_parse_keys(typed: str, keys: list[str], rest: str) -> None:
    assert parse_keys(typed) == (keys, rest)


def test_an_arrow_split_across_two_reads_is_one_key() -> None:
    keys, rest = parse_keys("d\x1b")
    assert (keys, rest) == (["right"], "\x1b")
    assert parse_keys(rest + "[B") == (["down"], "")


def test_session_counts_an_episode_cut_by_the_time_limit() -> None:
    world = load_map("chapter", max_steps=3)
    session = PlaySession(world, seed=0)
    for key in ("left", "left", "left", "left"):
        session.press(key)
    assert session.episode.rewards == [-5.0, -5.0, -5.0]
    assert session.episode.over and not session.episode.reached_goal
    assert "Time is up." in session.message or "over" in session.message


def test_piped_keys_and_json_summary(run: Run, monkeypatch: pytest.MonkeyPatch) -> None:
    import io
    import os

    read_end, write_end = os.pipe()
    os.write(write_end, b"ddsq")
    os.close(write_end)
    monkeypatch.setattr("sys.stdin", io.TextIOWrapper(io.FileIO(read_end)))
    code, out, _ = run("play", "--json")
    assert code == 0
    import json

    summary = json.loads(out)
    assert summary["episodes"][0]["rewards"] == [-1.0, -1.0, -10.0]
    assert summary["episodes"][0]["path"] == [0, 1, 2, 7]
