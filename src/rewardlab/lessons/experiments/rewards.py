"""8.15's reward mistakes: paying for moves, naive "closer" bonuses, no wall penalty."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from rewardlab.envs.maps import load_map
from rewardlab.envs.numbers import reward
from rewardlab.envs.rewards import Rewards
from rewardlab.lessons.experiments.base import (
    Arm,
    Experiment,
    ExperimentResult,
    Stated,
    greedy_walk,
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
    conclusion, findings = reward_per_move_conclusion(paid, cost)
    return ExperimentResult(
        "reward-per-move",
        "A reward per move makes the robot wander instead of finishing",
        seeds,
        [paid, cost],
        "reaches_goal",
        "share of seeds whose greedy walk reaches the goal",
        conclusion,
        {"map": "chapter", **settings},
        findings,
    )


def reward_per_move_conclusion(paid: Arm, cost: Arm) -> tuple[str, dict[str, Any]]:
    """The two lines and their findings, from the arm paid per move and the one charged."""
    stated = Stated()
    n = len(paid.per_seed["reaches_goal"])
    finding = (
        f"With {paid.label} the learned robot walks to the goal in "
        f"{stated.figure(paid, 'reaches_goal', after=f' of {n} seeds')} and late in training "
        f"scores {stated.figure(paid, 'late_return', style='signed', digits=1)} per episode by "
        f"wandering; with {cost.label} it reaches the goal in "
        f"{stated.figure(cost, 'reaches_goal')}, {stated.versus(cost, paid, 'reaches_goal')}."
    )
    correction = (
        "Design rewards carefully: pay for the outcome you want and make every move cost a little."
    )
    return f"{finding}\n{correction}", stated.findings


SHAPING_BONUS = 3.0
SHAPING_GAMMA = 0.99
"""With a bonus of 3 per step closer, stepping away (−1) and back (−1 + 3) nets +1 every
two moves; a robot patient enough (γ = 0.99) prefers that loop to finishing."""


def _shaped_walk(result: TrainResult) -> dict[str, float | bool]:
    numbers = greedy_walk(result)
    # A walk that loops has no route length to compare: NaN, left out of the mean.
    steps = numbers.pop("path_steps")
    numbers["goal_path_steps"] = steps if numbers["reaches_goal"] else math.nan
    # What training episodes scored, shaping bonus and all: not the world's own reward.
    numbers["late_return_with_bonus"] = numbers.pop("late_return")
    return numbers


def _shaping(seeds: list[int], episodes: int) -> ExperimentResult:
    world = load_map("chapter", rewards=Rewards(closer=SHAPING_BONUS), shaping_gamma=SHAPING_GAMMA)
    settings = {"episodes": episodes, "gamma": SHAPING_GAMMA}
    arms = [
        run_arm(label, world.replace(shaping=shaping), seeds, _shaped_walk, **settings)
        for label, shaping in (
            ("no shaping", "none"),
            ("naive closer bonus", "closer"),
            ("potential-based", "potential"),
        )
    ]
    conclusion, findings = shaping_conclusion(*arms, episodes=episodes)
    return ExperimentResult(
        "shaping",
        "A naive “closer to the goal” bonus versus potential-based shaping",
        seeds,
        arms,
        "reaches_goal",
        "share of seeds whose greedy walk reaches the goal",
        conclusion,
        {"map": "chapter", "closer": SHAPING_BONUS, **settings},
        findings,
        more_metrics=(("goal_path_steps", "steps of the greedy walks that reach the goal"),),
        curve_label="total reward of the episode, shaping bonus included",
    )


def shaping_conclusion(
    plain: Arm, naive: Arm, potential: Arm, *, episodes: int
) -> tuple[str, dict[str, Any]]:
    """The two lines and their findings: how often each walk reaches the goal, and how long
    the potential-shaped walks are against the unshaped ones."""
    stated = Stated()
    n = len(naive.per_seed["reaches_goal"])
    finding = (
        f"A naive {reward(SHAPING_BONUS)} bonus for each step closer lets the robot farm it by "
        "stepping away and back: its greedy walk reaches the goal in "
        f"{stated.figure(naive, 'reaches_goal', after=f' of {n} seeds')} against "
        f"{stated.figure(potential, 'reaches_goal')} with potential-based shaping of the same "
        f"size: {stated.versus(naive, potential, 'reaches_goal')}. The potential-shaped walks "
        f"that reach it take {stated.figure(potential, 'goal_path_steps', after=' steps')}, the "
        f"unshaped ones {stated.figure(plain, 'goal_path_steps')}: "
        f"{stated.versus(potential, plain, 'goal_path_steps')}."
    )
    correction = (
        "Shape with a potential (γ·Φ(s') − Φ(s)): in theory it leaves the best path unchanged, "
        f"though what a robot learns in {episodes} episodes can still differ; a naive bonus "
        "changes the best path itself."
    )
    return f"{finding}\n{correction}", stated.findings


def _no_wall_penalty(seeds: list[int], episodes: int) -> ExperimentResult:
    world = load_map("chapter")

    def measure(result: TrainResult) -> dict[str, float | bool]:
        numbers = greedy_walk(result)
        events = result.path.events if result.path is not None else []
        numbers["bumps_first"] = bool(events) and events[0] == "wall"
        return numbers

    settings = {"episodes": episodes}
    free = run_arm("wall 0", world.replace(rewards=Rewards(wall=0.0)), seeds, measure, **settings)
    rules = run_arm(f"wall {reward(world.rewards.wall)}", world, seeds, measure, **settings)
    conclusion, findings = no_wall_penalty_conclusion(free, rules, wall=world.rewards.wall)
    return ExperimentResult(
        "no-wall-penalty",
        "Ignoring the environment's rules: no penalty for hitting a wall",
        seeds,
        [free, rules],
        "reaches_goal",
        "share of seeds whose greedy walk reaches the goal",
        conclusion,
        {"map": "chapter", **settings},
        findings,
        more_metrics=(("bumps_first", "share of seeds whose greedy walk starts with a bump"),),
    )


def no_wall_penalty_conclusion(free: Arm, rules: Arm, *, wall: float) -> tuple[str, dict[str, Any]]:
    """The two lines and their findings, from the arm with free bumps and the one with
    ``wall`` a bump."""
    stated = Stated()
    n = len(free.per_seed["reaches_goal"])
    finding = (
        "When bumping into a wall costs nothing, the robot learns to stand still against it: "
        f"its first move is a bump in {stated.figure(free, 'bumps_first', after=f' of {n} seeds')} "
        f"and it reaches the goal in {stated.figure(free, 'reaches_goal')}; with a bump costing "
        f"{reward(wall)} it reaches the goal in {stated.figure(rules, 'reaches_goal')}, "
        f"{stated.versus(rules, free, 'reaches_goal')}."
    )
    correction = (
        "Define the boundaries and penalise invalid moves, or the cheapest move may be no move."
    )
    return f"{finding}\n{correction}", stated.findings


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
