"""8.6 and 8.15: no exploration, too much exploration, and too few episodes."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from rewardlab.envs.layout import GOAL
from rewardlab.envs.maps import load_map
from rewardlab.lessons.experiments.base import (
    Arm,
    Experiment,
    ExperimentResult,
    Measure,
    greedy_walk,
    percent,
    run_arm,
)

if TYPE_CHECKING:
    from rewardlab.agents.result import TrainResult


def _decaying_arm(world: Any, seeds: list[int], measure: Measure, episodes: int) -> Arm:
    """The remedy both exploration experiments compare with: ε from 1 down to 0.01."""
    return run_arm(
        "ε 1 → 0.01 (linear)",
        world,
        seeds,
        measure,
        episodes=episodes,
        epsilon=1.0,
        schedule="linear",
    )


def _no_exploration(seeds: list[int], episodes: int) -> ExperimentResult:
    # From the start the far goal is worth 4.58 (γ = 0.9) and the small one 0.8.
    world = load_map("two-goals")

    def measure(result: TrainResult) -> dict[str, float]:
        numbers = greedy_walk(result)
        path = result.path
        end = world.cell(path.states[-1]) if path is not None else ""
        numbers["big_goal"] = float(bool(path and path.reached_goal) and end == GOAL)
        return numbers

    greedy = run_arm("ε = 0", world, seeds, measure, episodes=episodes, epsilon=0.0)
    little = run_arm("ε = 0.1", world, seeds, measure, episodes=episodes, epsilon=0.1)
    decaying = _decaying_arm(world, seeds, measure, episodes)
    conclusion = (
        f"With ε = 0 the robot settles for the +2 goal next to it: it heads for the +10 goal "
        f"in {percent(greedy.mean('big_goal'))} of {len(seeds)} seeds "
        f"({percent(little.mean('big_goal'))} with ε = 0.1), and in "
        f"{percent(decaying.mean('big_goal'))} when it explores a lot early.\n"
        "Allow exploration during training: a robot that never tries a new path cannot find "
        "a better one."
    )
    return ExperimentResult(
        "no-exploration",
        "No exploration: the robot settles for the nearby small goal",
        seeds,
        [greedy, little, decaying],
        "big_goal",
        "share of seeds heading for the +10 goal",
        conclusion,
        {"map": "two-goals", "episodes": episodes},
    )


def _too_much_exploration(seeds: list[int], episodes: int) -> ExperimentResult:
    world = load_map("chapter")

    def measure(result: TrainResult) -> dict[str, float]:
        numbers = greedy_walk(result)
        numbers["training_success"] = float(result.successes.mean())
        return numbers

    random = run_arm("ε = 1", world, seeds, measure, episodes=episodes, epsilon=1.0)
    balanced = run_arm("ε = 0.1", world, seeds, measure, episodes=episodes, epsilon=0.1)
    decaying = _decaying_arm(world, seeds, measure, episodes)
    conclusion = (
        f"With ε = 1 the robot still acts at random at the end of training: "
        f"{random.mean('late_return'):+.0f} per episode in the last tenth, against "
        f"{balanced.mean('late_return'):+.0f} with ε = 0.1 and {decaying.mean('late_return'):+.0f} "
        f"with ε decaying (yet its Q-table knows the way: the greedy walk reaches the goal in "
        f"{percent(random.mean('reaches_goal'))} of {len(seeds)} seeds).\n"
        "Reduce exploration over time: explore early to learn, exploit later to collect the reward."
    )
    return ExperimentResult(
        "too-much-exploration",
        "Too much exploration: ε = 1 never uses what it has learned",
        seeds,
        [random, balanced, decaying],
        "late_return",
        "return per episode, last tenth of training",
        conclusion,
        {"map": "chapter", "episodes": episodes},
    )


EPISODE_BUDGETS = (10, 30, 100, 300)


def _too_few_episodes(seeds: list[int], episodes: int) -> ExperimentResult:
    world = load_map("maze")
    budgets = sorted({*(b for b in EPISODE_BUDGETS if b < episodes), episodes})

    def measure(result: TrainResult) -> dict[str, float]:
        numbers = greedy_walk(result)
        numbers["optimal"] = float(bool(result.optimal))
        return numbers

    arms = [run_arm(f"{n} episodes", world, seeds, measure, episodes=n) for n in budgets]
    fewest, most = arms[0], arms[-1]
    middle = " → ".join(percent(arm.mean("reaches_goal")) for arm in arms)
    conclusion = (
        f"On the 7 × 7 maze the learned robot reaches the goal in {middle} of {len(seeds)} seeds "
        f"after {' / '.join(str(n) for n in budgets)} episodes "
        f"(optimal route: {percent(fewest.mean('optimal'))} → {percent(most.mean('optimal'))}).\n"
        "Train over many episodes: a reward that arrives only at the end needs many trips "
        "to travel back."
    )
    return ExperimentResult(
        "too-few-episodes",
        "Too few episodes: the maze's reward has not travelled back yet",
        seeds,
        arms,
        "reaches_goal",
        "share of seeds whose robot reaches the goal",
        conclusion,
        {"map": "maze", "budgets": budgets},
    )


NO_EXPLORATION = Experiment(
    "no-exploration",
    "ε = 0 settles for a small nearby goal",
    "8.6, 8.15 No exploration",
    _no_exploration,
    episodes=300,
)
TOO_MUCH_EXPLORATION = Experiment(
    "too-much-exploration",
    "ε = 1 never exploits",
    "8.6, 8.15 Too much exploration",
    _too_much_exploration,
    episodes=300,
)
TOO_FEW_EPISODES = Experiment(
    "too-few-episodes",
    "Too few episodes on the maze",
    "8.15 Training too few episodes",
    _too_few_episodes,
    episodes=1000,
)
