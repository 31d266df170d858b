"""One meaning of success: an episode that ends at a goal, with the model or without it."""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

from rewardlab import train
from rewardlab.agents.gym_loop import NOT_THE_GOAL, episode_endings
from rewardlab.envs.convert import as_mdp
from rewardlab.envs.mdp import ENDINGS, Ending


class HiddenModel(gym.Wrapper[Any, Any, Any, Any]):
    """The env with its ``P`` table out of reach, so training must use ``env.step``."""

    @property
    def unwrapped(self) -> Any:
        return self


def test_cliffwalking_goal_counts_without_the_model() -> None:
    # CliffWalking-v1's goal pays −1 like any move: a rule "reward > 0" called every
    # model-free run a failure (late success rate 0.0 against the model's 1.0).
    with_model = train(gym.make("CliffWalking-v1"), episodes=300, seed=3)
    hidden = train(HiddenModel(gym.make("CliffWalking-v1")), episodes=300, seed=3)
    assert hidden.backend == "gym-step" and with_model.backend != "gym-step"
    np.testing.assert_array_equal(hidden.q, with_model.q)
    np.testing.assert_array_equal(hidden.successes, with_model.successes)
    assert hidden.successes[-60:].mean() == 1.0


@pytest.mark.slow
@pytest.mark.parametrize(
    ("env_id", "kwargs", "episodes", "settings", "at_least"),
    [
        ("FrozenLake-v1", {"is_slippery": True}, 3000, {"gamma": 0.99}, 0.3),
        ("Taxi-v4", {}, 1000, {"gamma": 0.95, "alpha": 0.5}, 0.95),
    ],
)
def test_success_rates_agree_with_and_without_the_model(
    env_id: str, kwargs: dict[str, Any], episodes: int, settings: dict[str, Any], at_least: float
) -> None:
    # The env's own randomness (slips, Taxi's start) differs from the kernel's stream, so
    # the runs differ; their late success rates agree within seed noise. Over 4 seeds ×
    # the last fifth of the episodes a rate near 0.4 has a binomial spread of about 0.014
    # per side: 0.1 is some seven spreads of the difference.
    late = episodes // 5
    rates = {}
    for hide in (False, True):
        runs = []
        for seed in range(4):
            env = gym.make(env_id, **kwargs)
            runs.append(
                train(HiddenModel(env) if hide else env, episodes=episodes, seed=seed, **settings)
            )
        rates[hide] = float(np.mean([run.successes[-late:].mean() for run in runs]))
    assert rates[False] >= at_least and rates[True] >= at_least
    assert abs(rates[True] - rates[False]) < 0.1


def test_the_model_marks_each_toy_text_goal() -> None:
    lake = as_mdp(gym.make("FrozenLake-v1"))
    goal_state = 15
    ended_at = lake.next_state[lake.goal]
    assert set(ended_at.tolist()) == {goal_state}
    holes = lake.terminated & (lake.next_state != goal_state) & (lake.prob > 0)
    assert holes.any() and not (lake.goal & holes).any()
    cliff = as_mdp(gym.make("CliffWalking-v1"))
    assert set(cliff.next_state[cliff.goal].tolist()) == {47}
    taxi = as_mdp(gym.make("Taxi-v4"))
    assert np.all(taxi.reward[taxi.goal] == 20.0)
    assert taxi.goal.sum() == np.sum(taxi.terminated & (taxi.prob > 0))


def test_model_free_ending_rule() -> None:
    ends = np.array([0.0, 1.0, math.nan, 0.0, 1.0, 0.5])
    # By reward: the best-paying end (1.0) is the goal, another that pays more than nothing a
    # small goal, the rest danger; a cut-off episode ran out of time, never a success.
    by_reward = episode_endings(ends, [None] * 6).tolist()
    assert [ENDINGS[code].label for code in by_reward] == [
        "danger", "goal", "time_limit", "danger", "goal", "small_goal",
    ]
    # The env's own word wins where it gives one: "no success" never leaves a goal.
    said = [int(Ending.GOAL), NOT_THE_GOAL, int(Ending.GOAL), None, NOT_THE_GOAL, None]
    assert [ENDINGS[code].label for code in episode_endings(ends, said).tolist()] == [
        "goal", "small_goal", "time_limit", "danger", "small_goal", "small_goal",
    ]
