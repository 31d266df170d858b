"""Map text parsing: one test per error kind, and round trips of random valid maps."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rewardlab as rl
from rewardlab.envs.layout import parse_layout
from rewardlab.errors import LayoutError, MapNotFoundError
from tests.reference import reference_values


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "the map is empty"),
        ("S . Q\n. . G", "row 1, column 3: found 'Q'"),
        ("S . .\n. G", "row 2 has 2 cells but row 1 has 3"),
        (". . .\n. . G", "the map has no start"),
        ("S . S\n. . G", "the map has 2 starts (row 1, column 1; row 1, column 3)"),
        ("S . .\n. . .", "the map has no goal"),
        ("S # .\n# # G", "no goal can be reached from the start at row 1, column 1"),
    ],
)
def test_each_layout_error_names_the_problem(text: str, message: str) -> None:
    with pytest.raises(LayoutError, match=message.replace("(", r"\(").replace(")", r"\)")):
        parse_layout(text)


def test_size_limits_name_the_side_and_the_range() -> None:
    with pytest.raises(
        LayoutError,
        match=r"the map has 3 columns, but a map needs 1 to 2 columns: remove some \(one symbol",
    ):
        parse_layout("S . G", max_side=2)
    with pytest.raises(LayoutError, match=r"the map has 1 row, but a map needs 2 to 9 rows: add"):
        parse_layout("S . G", min_side=2, max_side=9)


def test_spaces_between_cells_are_ignored() -> None:
    assert parse_layout("S . G").rows == parse_layout("S.G").rows == ("S.G",)


def test_unknown_map_name_lists_the_built_in_maps() -> None:
    with pytest.raises(MapNotFoundError, match="built-in maps are chapter, classroom, cliff"):
        rl.load_map("no-such-map")


def test_map_files_load_by_path(tmp_path: Path) -> None:
    path = tmp_path / "room.txt"
    path.write_text("S . #\n. . G\n", encoding="utf-8")
    world = rl.load_map(str(path))
    assert isinstance(world, rl.GridWorld)
    assert world.name == "room"
    assert world.layout.rows == ("S.#", "..G")


def test_a_broken_map_file_error_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "bad.txt"
    path.write_text("S . Z\n", encoding="utf-8")
    with pytest.raises(LayoutError, match=r"bad.txt: row 1, column 3: found 'Z'"):
        rl.load_map(str(path))


@st.composite
def valid_maps(draw: st.DrawFn) -> str:
    rows = draw(st.integers(2, 6))
    cols = draw(st.integers(2, 6))
    cells = [[draw(st.sampled_from(".....X#")) for _ in range(cols)] for _ in range(rows)]
    start = draw(st.tuples(st.integers(0, rows - 1), st.integers(0, cols - 1)))
    goal = draw(st.tuples(st.integers(0, rows - 1), st.integers(0, cols - 1)))
    if goal == start:
        goal = ((start[0] + 1) % rows, start[1])
    cells[start[0]][start[1]] = "S"
    cells[goal[0]][goal[1]] = "G"
    # Carve an L-shaped corridor so the goal is always reachable.
    r, c = start
    while c != goal[1]:
        c += 1 if goal[1] > c else -1
        if cells[r][c] == "#":
            cells[r][c] = "."
    while r != goal[0]:
        r += 1 if goal[0] > r else -1
        if cells[r][c] == "#":
            cells[r][c] = "."
    return "\n".join(" ".join(row) for row in cells)


@settings(max_examples=60, deadline=None)
@given(valid_maps(), st.sampled_from([0.5, 0.9, 0.99]))
def test_random_valid_maps_round_trip_and_solve(text: str, gamma: float) -> None:
    layout = parse_layout(text)
    assert parse_layout(layout.to_text()) == layout
    world = rl.GridWorld(layout=layout)
    plan = rl.value_iteration(world, gamma=gamma)
    expected = reference_values(text, gamma)
    for (r, c), value in expected.items():
        assert plan.v[layout.state(r, c)] == pytest.approx(value, abs=1e-6)
    assert all(plan.policy[goal] == -1 for goal in layout.goals)
