"""The mistakes experiments: the registry, and every conclusion checked over many seeds."""

from __future__ import annotations

from pathlib import Path

import pytest

from rewardlab.errors import ConfigError
from rewardlab.lessons.experiments import EXPERIMENTS, ExperimentResult, experiment

SEEDS = 20


def test_registry_names_every_mistake_of_the_chapter() -> None:
    assert list(EXPERIMENTS) == [
        "reward-per-move",
        "shaping",
        "no-exploration",
        "too-much-exploration",
        "too-few-episodes",
        "no-wall-penalty",
        "cliff-walk",
        "max-bias",
    ]
    assert all(name == e.name for name, e in EXPERIMENTS.items())


def test_unknown_experiment_lists_the_known_ones() -> None:
    with pytest.raises(
        ConfigError, match=r"there is no experiment 'cliff'; the experiments are reward"
    ):
        experiment("cliff")


@pytest.mark.parametrize(("seeds", "episodes"), [(1, None), (2, 0), (True, None)])
def test_one_seed_is_refused(seeds: int, episodes: int | None) -> None:
    with pytest.raises(ConfigError, match=r"seeds|episodes"):
        EXPERIMENTS["shaping"].run(seeds=seeds, episodes=episodes)


def test_same_seeds_same_numbers_and_a_figure(tmp_path: Path) -> None:
    first = EXPERIMENTS["reward-per-move"].run(seeds=2, episodes=50)
    again = EXPERIMENTS["reward-per-move"].run(seeds=2, episodes=50)
    assert first.to_dict() == again.to_dict()
    assert first.arms[0].returns.shape == (2, 50)
    assert len(first.conclusion.splitlines()) == 2
    first.figure().savefig(tmp_path / "e.png")
    assert (tmp_path / "e.png").read_bytes()[:4] == b"\x89PNG"


@pytest.fixture(scope="module")
def results() -> dict[str, ExperimentResult]:
    return {name: e.run(seeds=SEEDS) for name, e in EXPERIMENTS.items()}


@pytest.mark.slow
def test_reward_per_move_makes_the_robot_wander(results: dict[str, ExperimentResult]) -> None:
    result = results["reward-per-move"]
    paid, cost = result.arm("+1 per move"), result.arm("−1 per move")
    assert paid.mean("reaches_goal") < 0.2 < 0.9 < cost.mean("reaches_goal")
    assert paid.mean("late_return") > 50  # it collects +1 a move until the time limit


@pytest.mark.slow
def test_naive_shaping_loops_and_potential_shaping_does_not(
    results: dict[str, ExperimentResult],
) -> None:
    result = results["shaping"]
    assert result.arm("naive closer bonus").mean("reaches_goal") < 0.7
    assert result.arm("potential-based").mean("reaches_goal") >= 0.95
    assert result.arm("no shaping").mean("reaches_goal") >= 0.95


@pytest.mark.slow
def test_no_exploration_settles_for_the_small_goal(results: dict[str, ExperimentResult]) -> None:
    result = results["no-exploration"]
    assert result.arm("ε = 0").mean("big_goal") <= 0.1
    assert result.arm("ε = 0").mean("reaches_goal") == 1.0  # it does finish: at the +2 goal
    assert result.arm("ε 1 → 0.01 (linear)").mean("big_goal") >= 0.7


@pytest.mark.slow
def test_too_much_exploration_never_exploits(results: dict[str, ExperimentResult]) -> None:
    result = results["too-much-exploration"]
    random, balanced = result.arm("ε = 1"), result.arm("ε = 0.1")
    decaying = result.arm("ε 1 → 0.01 (linear)")
    assert random.mean("late_return") < -100
    assert balanced.mean("late_return") > -5 and decaying.mean("late_return") > -5
    assert random.mean("reaches_goal") >= 0.9  # off-policy: it learned, it just never used it


@pytest.mark.slow
def test_too_few_episodes_do_not_solve_the_maze(results: dict[str, ExperimentResult]) -> None:
    result = results["too-few-episodes"]
    shares = {arm.label: arm.mean("reaches_goal") for arm in result.arms}
    assert shares["10 episodes"] <= 0.1 and shares["30 episodes"] <= 0.2
    assert shares["1000 episodes"] >= 0.95
    assert result.arm("1000 episodes").mean("optimal") >= 0.9


@pytest.mark.slow
def test_no_wall_penalty_teaches_standing_still(results: dict[str, ExperimentResult]) -> None:
    result = results["no-wall-penalty"]
    free, rules = result.arm("wall 0"), result.arm("wall −5")
    assert free.mean("bumps_first") >= 0.9 and free.mean("reaches_goal") <= 0.1
    assert rules.mean("reaches_goal") >= 0.95 and rules.mean("bumps_first") == 0.0
