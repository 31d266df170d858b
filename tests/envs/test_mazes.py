"""Generated mazes are valid, repeatable, and build and solve quickly."""

from __future__ import annotations

import pytest

from rewardlab.envs.layout import parse_layout
from rewardlab.envs.mazes import generate_maze
from rewardlab.errors import ConfigError
from rewardlab.planning import value_iteration


def test_a_maze_is_a_valid_map_with_one_way_through() -> None:
    world = generate_maze(21, 31, seed=4)
    again = parse_layout(world.layout.to_text())  # the full validity checks
    assert again.rows == world.layout.rows
    open_cells = sum(ch != "#" for _, _, ch in world.layout.cells())
    # A tree: one fewer corridor than rooms, so open cells = 2·rooms − 1.
    assert open_cells == 2 * 11 * 16 - 1
    assert world.layout.goal_distance[world.start_state] is not None


def test_same_seed_same_maze() -> None:
    assert generate_maze(15, 15, seed=1).layout == generate_maze(15, 15, seed=1).layout
    assert generate_maze(15, 15, seed=1).layout != generate_maze(15, 15, seed=2).layout


def test_the_maze_is_solved_along_its_only_path() -> None:
    world = generate_maze(11, 11, seed=0)
    plan = value_iteration(world, gamma=1.0)
    distance = world.layout.goal_distance[world.start_state]
    assert distance is not None
    assert plan.v[world.start_state] == pytest.approx(-(distance - 1) + 10)


def test_bad_sizes_name_the_field() -> None:
    with pytest.raises(ConfigError, match="rows"):
        generate_maze(2, 10)
    with pytest.raises(ConfigError, match="seed"):
        generate_maze(10, 10, seed=-1)
