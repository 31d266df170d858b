"""The Gymnasium side: our ids pass the env checker, and toy-text envs convert exactly."""

from __future__ import annotations

import warnings
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rewardlab as rl


@pytest.mark.parametrize(
    ("env_id", "kwargs"),
    [
        ("rewardlab/GridWorld-v0", {}),
        ("rewardlab/GridWorld-v0", {"map": "slippery", "render_mode": "ansi"}),
        ("rewardlab/GridWorld-v0", {"map": "cliff", "danger": "restart"}),
        ("rewardlab/LineWorld-v0", {"danger": 2, "render_mode": "ansi"}),
    ],
)
def test_registered_ids_pass_the_env_checker_without_warnings(
    env_id: str, kwargs: dict[str, Any]
) -> None:
    env = gym.make(env_id, **kwargs)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    assert [str(w.message) for w in caught] == []


def test_info_explains_each_step_and_ansi_draws_the_grid() -> None:
    env = gym.make("rewardlab/GridWorld-v0", render_mode="ansi")
    state, _ = env.reset(seed=0)
    assert state == 0
    state, reward, terminated, truncated, info = env.step(int(rl.Action.UP))
    assert (state, reward, terminated, truncated) == (0, -5.0, False, False)
    assert info["event"] == "wall" and info["message"] == "hit the wall: -5"
    picture = env.render()
    assert isinstance(picture, str)  # render_mode="ansi"
    assert picture.splitlines()[0].startswith("🤖")
    assert "🏁" in picture and "⚠️" in picture


def test_time_limit_truncates_and_never_terminates() -> None:
    env = gym.make("rewardlab/GridWorld-v0", max_steps=3)
    env.reset(seed=0)
    flags = [env.step(int(rl.Action.UP))[2:4] for _ in range(3)]
    assert flags == [(False, False), (False, False), (False, True)]


def test_frozen_lake_equals_our_slippery_map() -> None:
    ours = rl.value_iteration("slippery", gamma=0.99)
    theirs = rl.value_iteration(gym.make("FrozenLake-v1", is_slippery=True), gamma=0.99)
    assert np.max(np.abs(ours.v - theirs.v)) < 1e-12
    assert theirs.v[0] == pytest.approx(0.5420, abs=1e-4)


def test_cliff_walking_converts_with_its_goal_as_terminal() -> None:
    theirs = rl.value_iteration(gym.make("CliffWalking-v1"), gamma=1.0)
    ours = rl.value_iteration("cliff", gamma=1.0)
    assert theirs.v[36] == ours.v[36] == -13.0
    assert np.max(np.abs(ours.v - theirs.v)) == 0.0
    assert theirs.policy[47] == -1


def test_taxi_converts_and_solves() -> None:
    plan = rl.value_iteration(gym.make("Taxi-v4"), gamma=0.99)
    assert plan.q.shape == (500, 6)
    assert plan.mdp.start.sum() == pytest.approx(1.0)
    assert plan.v.max() == 20.0  # passenger aboard at the destination: drop off, +20
    assert float(plan.mdp.start @ plan.v) == pytest.approx(6.3275, abs=1e-4)
