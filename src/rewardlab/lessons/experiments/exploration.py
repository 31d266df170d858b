"""8.6 and 8.15: no exploration, too much exploration, and too few episodes."""

from __future__ import annotations

from collections import deque
from typing import TYPE_CHECKING, Any

import numpy as np

from rewardlab.envs.maps import load_map
from rewardlab.envs.mdp import Ending
from rewardlab.envs.numbers import reward
from rewardlab.lessons.experiments.base import (
    Arm,
    Experiment,
    ExperimentResult,
    Measure,
    Stated,
    greedy_walk,
    run_arm,
)

if TYPE_CHECKING:
    from rewardlab.agents.result import TrainResult
    from rewardlab.envs.maps import World
    from rewardlab.envs.mdp import TabularMDP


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


def moves_to(mdp: TabularMDP, ending: Ending) -> int | None:
    """Fewest moves from the start to an episode ending of this kind (the goal, the small
    goal), each move going where it is aimed; ``None`` when none can get there."""
    moves = {mdp.start_state: 0}
    queue = deque([mdp.start_state])
    while queue:
        state = queue.popleft()
        for action in range(mdp.n_actions):
            aimed = mdp.prob[state, action] > 0
            if mdp.slipped is not None:
                aimed &= ~mdp.slipped[state, action]
            for k in np.flatnonzero(aimed):
                if mdp.endings[state, action, k] == ending:
                    return moves[state] + 1
                after = int(mdp.next_state[state, action, k])
                if not mdp.terminated[state, action, k] and after not in moves:
                    moves[after] = moves[state] + 1
                    queue.append(after)
    return None


def _no_exploration(seeds: list[int], episodes: int) -> ExperimentResult:
    world = load_map("two-goals")

    def measure(result: TrainResult) -> dict[str, float | bool]:
        numbers = greedy_walk(result)
        path = result.path
        numbers["reaches_small_goal"] = path is not None and path.ending is Ending.SMALL_GOAL
        return numbers

    greedy = run_arm("ε = 0", world, seeds, measure, episodes=episodes, epsilon=0.0)
    little = run_arm("ε = 0.1", world, seeds, measure, episodes=episodes, epsilon=0.1)
    decaying = _decaying_arm(world, seeds, measure, episodes)
    conclusion, findings = no_exploration_conclusion(greedy, little, decaying, world=world)
    return ExperimentResult(
        "no-exploration",
        "No exploration: the robot settles for the nearby small goal",
        seeds,
        [greedy, little, decaying],
        "reaches_goal",
        f"share of seeds whose greedy walk reaches the goal ({reward(world.rewards.goal)})",
        conclusion,
        {"map": "two-goals", "episodes": episodes},
        findings,
        more_metrics=(
            (
                "reaches_small_goal",
                "share of seeds whose greedy walk ends at the small goal "
                f"({reward(world.rewards.small_goal)})",
            ),
        ),
    )


def no_exploration_conclusion(
    greedy: Arm, little: Arm, decaying: Arm, *, world: World
) -> tuple[str, dict[str, Any]]:
    """The two lines and their findings, from the arms with ε = 0, ε = 0.1 and ε decaying."""
    stated = Stated()
    n = len(greedy.per_seed["reaches_goal"])
    small, goal = reward(world.rewards.small_goal), reward(world.rewards.goal)
    mdp = world.mdp()
    finding = (
        f"With ε = 0 the robot settles for the small goal ({small}) "
        f"{moves_to(mdp, Ending.SMALL_GOAL)} moves from the start: its greedy walk ends there in "
        f"{stated.figure(greedy, 'reaches_small_goal', after=f' of {n} seeds')} and at the "
        f"goal ({goal}, {moves_to(mdp, Ending.GOAL)} moves away) in "
        f"{stated.figure(greedy, 'reaches_goal')}; with ε = 0.1 it reaches the goal in "
        f"{stated.figure(little, 'reaches_goal')}, and exploring a lot early in "
        f"{stated.figure(decaying, 'reaches_goal')}, "
        + stated.versus(
            decaying,
            greedy,
            "reaches_goal",
            more="more than with ε = 0",
            less="less than with ε = 0",
        )
        + "."
    )
    correction = (
        "Allow exploration during training: a robot that never tries a new path cannot find "
        "a better one."
    )
    return f"{finding}\n{correction}", stated.findings


def _too_much_exploration(seeds: list[int], episodes: int) -> ExperimentResult:
    world = load_map("chapter")

    def measure(result: TrainResult) -> dict[str, float | bool]:
        numbers = greedy_walk(result)
        numbers["training_success"] = float(result.successes.mean())
        return numbers

    random = run_arm("ε = 1", world, seeds, measure, episodes=episodes, epsilon=1.0)
    balanced = run_arm("ε = 0.1", world, seeds, measure, episodes=episodes, epsilon=0.1)
    decaying = _decaying_arm(world, seeds, measure, episodes)
    conclusion, findings = too_much_exploration_conclusion(random, balanced, decaying)
    return ExperimentResult(
        "too-much-exploration",
        "Too much exploration: ε = 1 never uses what it has learned",
        seeds,
        [random, balanced, decaying],
        "late_return",
        "return per episode, last tenth of training",
        conclusion,
        {"map": "chapter", "episodes": episodes},
        findings,
    )


def too_much_exploration_conclusion(
    random: Arm, balanced: Arm, decaying: Arm
) -> tuple[str, dict[str, Any]]:
    """The two lines and their findings, from the arms with ε = 1, ε = 0.1 and ε decaying."""
    stated = Stated()
    n = len(random.per_seed["reaches_goal"])

    def late(arm: Arm) -> str:
        return stated.figure(arm, "late_return", style="signed", digits=1)

    finding = (
        "With ε = 1 the robot still acts at random at the end of training: "
        f"{late(random)} per episode in the last tenth, against {late(balanced)} with ε = 0.1 "
        f"and {late(decaying)} with ε decaying, "
        + stated.versus(
            decaying,
            balanced,
            "late_return",
            digits=1,
            more="more than ε = 0.1",
            less="less than ε = 0.1",
        )
        + "; yet its Q-table knows the way: the greedy walk reaches the goal in "
        f"{stated.figure(random, 'reaches_goal', after=f' of {n} seeds')}."
    )
    correction = (
        "Reduce exploration over time: explore early to learn, exploit later to collect the reward."
    )
    return f"{finding}\n{correction}", stated.findings


EPISODE_BUDGETS = (10, 30, 100, 300)


def _too_few_episodes(seeds: list[int], episodes: int) -> ExperimentResult:
    world = load_map("maze")
    budgets = sorted({*(b for b in EPISODE_BUDGETS if b < episodes), episodes})

    def measure(result: TrainResult) -> dict[str, float | bool]:
        numbers = greedy_walk(result)
        numbers["optimal"] = bool(result.optimal)
        return numbers

    arms = [run_arm(f"{n} episodes", world, seeds, measure, episodes=n) for n in budgets]
    conclusion, findings = too_few_episodes_conclusion(arms, budgets, world=world)
    return ExperimentResult(
        "too-few-episodes",
        "Too few episodes: the maze's reward has not travelled back yet",
        seeds,
        arms,
        "reaches_goal",
        "share of seeds whose greedy walk reaches the goal",
        conclusion,
        {"map": "maze", "budgets": budgets},
        findings,
    )


def too_few_episodes_conclusion(
    arms: list[Arm], budgets: list[int], *, world: World
) -> tuple[str, dict[str, Any]]:
    """The two lines and their findings, from one arm per episode budget (fewest first)."""
    stated = Stated()
    n = len(arms[0].per_seed["reaches_goal"])
    fewest, most = arms[0], arms[-1]
    first, *rest = zip(arms, budgets, strict=True)
    shares = [
        stated.figure(first[0], "reaches_goal", after=f" of {n} seeds after {first[1]} episodes")
    ]
    shares += [f"{stated.figure(arm, 'reaches_goal')} after {budget}" for arm, budget in rest]
    listed = ", ".join(shares[:-1]) + f" and {shares[-1]}" if len(shares) > 1 else shares[0]
    rows, cols = world.shape
    finding = (
        f"On the {rows} × {cols} maze the learned robot reaches the goal in {listed}: "
        + stated.versus(
            most,
            fewest,
            "reaches_goal",
            more=f"more with {budgets[-1]} episodes than with {budgets[0]}",
            less=f"less with {budgets[-1]} episodes than with {budgets[0]}",
        )
        + f"; its greedy policy is optimal in {stated.figure(fewest, 'optimal')} after "
        f"{budgets[0]} and {stated.figure(most, 'optimal')} after {budgets[-1]}."
    )
    correction = (
        "Train over many episodes: a reward that arrives only at the end needs many trips "
        "to travel back."
    )
    return f"{finding}\n{correction}", stated.findings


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
