"""The chapter's examples run for real and print what Python really prints."""

from __future__ import annotations

import random

import numpy as np
import pytest

from rewardlab.errors import ConfigError
from rewardlab.lessons.examples import example_ids, run_example


def test_every_example_is_listed() -> None:
    assert example_ids() == ["8.10", "8.11", "8.12", "8.13", "activity-3"]


def test_8_10_prints_four_lines_per_step() -> None:
    lines = run_example("8.10").output.splitlines()
    assert lines[:4] == ["Robot moved to position: 1", "Reward: -1", "Total Reward: -1", "-----"]
    assert lines[4:6] == ["Robot entered danger.", "Reward: -10"]
    assert [line for line in lines if line.startswith("Total")] == [
        "Total Reward: -1",
        "Total Reward: -11",
        "Total Reward: -12",
        "Total Reward: -2",
    ]
    assert len(lines) == 16


def test_8_11_prints_the_zero_table() -> None:
    assert run_example("8.11").output == str(np.zeros((5, 2))) + "\n"


def test_8_12_prints_the_real_floating_point_result() -> None:
    run = run_example("8.12")
    assert run.output == "Updated Q-Value: 1.4500000000000002\n"
    assert run.example.chapter_output == "Updated Q-Value: 1.45\n"
    assert run.example.note.startswith("0.1 has no exact binary form (14.5 does)")


def test_8_13_is_seeded_and_compared_with_q_star() -> None:
    state = random.getstate()
    first, again, other = (
        run_example("8.13", seed=0),
        run_example("8.13", seed=0),
        run_example("8.13", seed=1),
    )
    assert random.getstate() == state  # the chapter's `import random` got a private generator
    assert first.output == again.output != other.output
    assert first.output.startswith("Trained Q-Table:\n[[")
    assert "Exact Q* from value iteration" in first.follow_up
    assert "[ 3.122  4.58 ]" in first.follow_up
    assert "Largest gap |Q − Q*| = 0.002." in first.follow_up
    assert "Random moves are enough here" in first.follow_up


def test_activity_3_builds_a_6_by_4_table() -> None:
    assert run_example("activity-3").output.splitlines()[0] == "(6, 4)"


def test_unknown_example_lists_the_ids() -> None:
    with pytest.raises(ConfigError, match=r"no example '9\.1'; the examples are 8\.10, 8\.11"):
        run_example("9.1")
