"""8.15's reward mistakes: paying for moves, naive "closer" bonuses, no wall penalty."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rewardlab.envs.maps import load_map
from rewardlab.envs.rewards import Rewards
from rewardlab.lessons.experiments.base import (
    Experiment,
    ExperimentResult,
    greedy_walk,
    percent,
    run_arm,
)

if TYPE_CHECKING:
    from rewardlab.agents.result import TrainResult

PATIENT_GAMMA = 0.95
"""With γ = 0.9 and +1 a move, wandering forever is worth exactly 1/(1−γ) = 10, the same as
the goal, so the mistake would only tie; a slightly more patient robot makes it win."""


def _reward_per_move(seeds: list[int], episodes: int) -> ExperimentResult:
    world = load_map("chapter")
    settings = {"episodes": episodes, "gamma": PATIENT_GAMMA}
    paid = run_arm(
        "+1 per move", world.replace(rewards=Rewards(step=1.0)), seeds, greedy_walk, **settings
    )
    cost = run_arm("−1 per move", world, seeds, greedy_walk, **settings)
    conclusion = (
        f"With +1 per move the learned robot walks to the goal in "
        f"{percent(paid.mean('reaches_goal'))} of {len(seeds)} seeds (late episodes score "
        f"{paid.mean('late_return'):+.0f} by wandering); "
        f"with −1 per move in {percent(cost.mean('reaches_goal'))}.\n"
        "Design rewards carefully: pay for the outcome you want and make every move cost a little."
    )
    return ExperimentResult(
        "reward-per-move",
        "A reward per move makes the robot wander instead of finishing",
        seeds,
        [paid, cost],
        "reaches_goal",
        "share of seeds whose robot reaches the goal",
        conclusion,
        {"map": "chapter", **settings},
    )


SHAPING_BONUS = 3.0
SHAPING_GAMMA = 0.99
"""With a bonus of 3 per step closer, stepping away (−1) and back (−1 + 3) nets +1 every
two moves; a robot patient enough (γ = 0.99) prefers that loop to finishing."""


def _shaping(seeds: list[int], episodes: int) -> ExperimentResult:
    world = load_map("chapter", rewards=Rewards(closer=SHAPING_BONUS), shaping_gamma=SHAPING_GAMMA)
    settings = {"episodes": episodes, "gamma": SHAPING_GAMMA}
    arms = [
        run_arm(label, world.replace(shaping=shaping), seeds, greedy_walk, **settings)
        for label, shaping in (
            ("no shaping", "none"),
            ("naive closer bonus", "closer"),
            ("potential-based", "potential"),
        )
    ]
    plain, naive, potential = arms
    conclusion = (
        f"A naive +{SHAPING_BONUS:g} bonus for each step closer lets the robot farm it by "
        f"stepping away and back: it reaches the goal in {percent(naive.mean('reaches_goal'))} "
        f"of {len(seeds)} seeds, against {percent(potential.mean('reaches_goal'))} with "
        f"potential-based shaping of the same size and {percent(plain.mean('reaches_goal'))} "
        "without shaping.\n"
        "Shape with a potential (γ·Φ(s') − Φ(s)): it guides learning without changing the "
        "best path."
    )
    return ExperimentResult(
        "shaping",
        "A naive “closer to the goal” bonus versus potential-based shaping",
        seeds,
        arms,
        "reaches_goal",
        "share of seeds whose robot reaches the goal",
        conclusion,
        {"map": "chapter", "closer": SHAPING_BONUS, **settings},
    )


def _no_wall_penalty(seeds: list[int], episodes: int) -> ExperimentResult:
    world = load_map("chapter")

    def measure(result: TrainResult) -> dict[str, float]:
        numbers = greedy_walk(result)
        events = result.path.events if result.path is not None else []
        numbers["bumps_first"] = float(bool(events) and events[0] == "wall")
        return numbers

    settings = {"episodes": episodes}
    free = run_arm("wall 0", world.replace(rewards=Rewards(wall=0.0)), seeds, measure, **settings)
    rules = run_arm("wall −5", world, seeds, measure, **settings)
    conclusion = (
        f"When bumping into a wall costs nothing, the robot learns to stand still against it "
        f"(first move a bump in {percent(free.mean('bumps_first'))} of {len(seeds)} seeds, goal "
        f"reached in {percent(free.mean('reaches_goal'))}); with −5 it reaches the goal in "
        f"{percent(rules.mean('reaches_goal'))}.\n"
        "Define the boundaries and penalise invalid moves, or the cheapest move may be no move."
    )
    return ExperimentResult(
        "no-wall-penalty",
        "Ignoring the environment's rules: no penalty for hitting a wall",
        seeds,
        [free, rules],
        "reaches_goal",
        "share of seeds whose robot reaches the goal",
        conclusion,
        {"map": "chapter", **settings},
    )


REWARD_PER_MOVE = Experiment(
    "reward-per-move",
    "A reward per move makes the robot wander",
    "8.15 Reward is poorly designed",
    _reward_per_move,
    episodes=300,
)
SHAPING = Experiment(
    "shaping",
    "Naive closer bonus vs potential-based shaping",
    "8.4, 8.15 Reward is poorly designed",
    _shaping,
    episodes=500,
)
NO_WALL_PENALTY = Experiment(
    "no-wall-penalty",
    "No penalty for hitting a wall",
    "8.15 Ignoring environment rules",
    _no_wall_penalty,
    episodes=300,
)
