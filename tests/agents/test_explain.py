"""Each recorded update says what really happened, in its own learner's terms.

The records are checked against a replay written here from the trace's own numbers: the
table before each update, the moves tied for best when the robot chose, how it chose, and
each learner's future term.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import rewardlab as rl
from rewardlab.envs.numbers import number


def replayed_tables(result: rl.TrainResult) -> list[np.ndarray]:
    """The Q-table before each recorded update (one-table learners), from ``trace_q``."""
    assert result.trace_q is not None
    table = result.trace_q.copy()
    before = []
    for record in result.trace:
        before.append(table.copy())
        table[record["state"], record["action"]] = record["new_q"]
    return before


@pytest.mark.parametrize("algo", ["q_learning", "sarsa", "expected_sarsa"])
def test_how_each_move_was_chosen_is_what_the_table_says(algo: str) -> None:
    result = rl.train("chapter", algo=algo, episodes=40, seed=3, epsilon=0.3, trace=150)
    choices = set()
    tables = replayed_tables(result)
    for i, (record, table) in enumerate(zip(result.trace, tables, strict=True)):
        # SARSA picks its next move inside an update, before writing it: on the table as it
        # stood before the previous record (a bump into a wall updates the very row it reads).
        previous = result.trace[i - 1] if i else None
        if algo == "sarsa" and previous and previous["episode"] == record["episode"]:
            table = tables[i - 1]
        row = table[record["state"]]
        best = np.flatnonzero(row == row.max()).tolist()
        assert record["best"] == best and record["best_value"] == row.max()
        chosen_is_best = record["action"] in best
        choice = record["choice"]
        choices.add(choice)
        # A random move that lands on a best one is said to be so; greedy moves are best ones.
        assert chosen_is_best == (choice in ("greedy", "random_best"))
        assert record["explored"] == (choice != "greedy")
        if choice == "random_best":
            assert "which happened to be" in record["move"]
        if choice == "greedy" and len(best) > 1:
            assert record["move"].count("were all its best") == 1
    assert choices == {"greedy", "random", "random_best"}


def test_episode_random_move_counts_match_the_trace() -> None:
    result = rl.train("chapter", episodes=5, seed=1, epsilon=0.3, trace=1000)
    for episode in range(5):
        records = [r for r in result.trace if r["episode"] == episode]
        assert len(records) == result.lengths[episode]
        assert sum(r["explored"] for r in records) == result.explored[episode]


def test_expected_sarsa_says_its_weighted_average_never_the_best_q() -> None:
    result = rl.train("chapter", algo="expected_sarsa", episodes=30, seed=0, trace=75)
    for record, table in zip(result.trace, replayed_tables(result), strict=True):
        assert "best Q-value" not in record["result"]
        if record["terminated"]:
            assert "no future term" in record["result"]
            continue
        following = table[record["next_state"]]
        epsilon = record["epsilon"]
        average = epsilon * following.mean() + (1 - epsilon) * following.max()
        assert record["future"] == pytest.approx(average, abs=1e-12)
        assert (record["next_best"], record["next_mean"]) == pytest.approx(
            (following.max(), following.mean()), abs=1e-12
        )
        assert f"average {number(record['future'])}" in record["result"]


def test_sarsa_values_the_move_it_takes_next() -> None:
    result = rl.train("chapter", algo="sarsa", episodes=30, seed=0, epsilon=0.3, trace=120)
    trace = result.trace
    for record, following in itertools.pairwise(trace):
        if record["terminated"]:
            continue
        assert following["episode"] == record["episode"]
        # The move SARSA valued is the move it then made, chosen the way it says.
        assert record["next_action"] == following["action"]
        assert record["next_choice"] == following["choice"]
        name = result.mdp.action_names[following["action"]]  # type: ignore[union-attr]
        assert f"the move it takes next is {name}" in record["result"]


def test_double_q_says_which_table_values_which_move() -> None:
    result = rl.train("chapter", algo="double_q", episodes=20, seed=0, trace=60)
    tables = {record["table"] for record in result.trace}
    assert tables == {"A", "B"}
    for record in result.trace:
        if record["terminated"]:
            continue
        other = "B" if record["table"] == "A" else "A"
        name = result.mdp.action_names[record["next_action"]]  # type: ignore[union-attr]
        assert (
            f"table {record['table']}'s best move is {name}, and table {other} values" in (
                record["result"]
            )
        )


@pytest.mark.parametrize("algo", ["q_learning", "sarsa", "expected_sarsa", "double_q"])
def test_the_formula_is_the_update(algo: str) -> None:
    result = rl.train("cliff", algo=algo, episodes=10, seed=0, trace=40)
    for record in result.trace:
        assert record["new_q"] == pytest.approx(
            record["old_q"] + record["alpha"] * (record["target"] - record["old_q"]), abs=1e-12
        )
        assert record["formula"].endswith(f"= {number(record['new_q'])}")
        assert record["move"].startswith("In row ")  # never a bare state number


def test_monte_carlo_explains_its_return() -> None:
    result = rl.train("chapter", algo="monte_carlo", episodes=3, seed=0, trace=30)
    assert result.trace
    for record in result.trace:
        assert "Monte Carlo waited for the end of the episode" in record["result"]
        assert f"G = {number(record['target'])}" in record["result"]
        assert record["new_q"] == pytest.approx(
            record["old_q"] + record["alpha"] * (record["target"] - record["old_q"]), abs=1e-12
        )
