"""`show` and `play` ask the world which rules it has, instead of checking its type."""

from __future__ import annotations

import json

from .conftest import Run


def test_show_prints_a_grids_rules_and_none_for_the_line(run: Run) -> None:
    code, out, _ = run("show", "--map", "slippery")
    assert code == 0
    assert out.splitlines()[-1] == "danger: end  slip: 0.666667  max steps: 100"
    code, out, _ = run("show", "--map", "line")
    assert code == 0
    assert out.splitlines()[-1] == "rewards: goal +10  step -1  wall -1  danger -10"


def test_show_json_gives_a_grids_map_text_and_null_for_the_line(run: Run) -> None:
    grid = json.loads(run("show", "--map", "detour", "--json")[1])
    assert grid["map"] == "S . . . .\n. . . . .\nX X X X .\n. . . . .\nG . . . .\n"
    line = json.loads(run("show", "--map", "line", "--json")[1])
    assert (line["map"], line["shape"]) == (None, [1, 5])


def test_play_refuses_slip_on_the_line_by_name(run: Run) -> None:
    code, out, err = run("play", "--map", "line", "--slip", "0.1")
    assert (code, out) == (2, "")
    assert err == "error: slip does not apply to the 1-D map 'line'; leave it out\n"


def test_show_lists_the_small_goals_reward_where_the_map_has_one(run: Run) -> None:
    code, out, _ = run("show", "--map", "two-goals")
    assert code == 0
    assert "rewards: goal +10  small goal +2  step -1  wall -5  danger -10" in out
