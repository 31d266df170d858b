"""The Python twin and the numba kernel give the same bytes for the same seed."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

from rewardlab import TrainResult, train
from rewardlab.agents.config import SCHEDULES
from rewardlab.envs.maps import load_map

ALGOS = ("q_learning", "sarsa", "expected_sarsa", "double_q")
ENVS: dict[str, Callable[[], object]] = {
    "cliff": lambda: "cliff",
    "slippery chapter": lambda: load_map("chapter").replace(slip=0.2),
    "FrozenLake 4x4 slippery (P table)": lambda: gym.make("FrozenLake-v1", is_slippery=True),
    "Taxi (P table, random start)": lambda: gym.make("Taxi-v4"),
}


def _fields(result: TrainResult) -> tuple[list[bytes], list[dict[str, Any]]]:
    arrays = (result.q, result.returns, result.lengths, result.successes, result.explored)
    return [a.tobytes() for a in arrays], result.trace


@pytest.mark.parametrize("env_name", list(ENVS))
@pytest.mark.parametrize("algo", ALGOS)
@pytest.mark.parametrize("schedule", SCHEDULES)
def test_python_and_numba_give_identical_bytes(env_name: str, algo: str, schedule: str) -> None:
    env = ENVS[env_name]()
    runs = [
        train(env, algo=algo, schedule=schedule, episodes=80, seed=3, trace=4, backend=backend)
        for backend in ("python", "numba")
    ]
    assert [r.backend for r in runs] == ["python", "numba"]
    assert _fields(runs[0]) == _fields(runs[1])
    assert runs[0].steps > 0


def test_different_seeds_differ() -> None:
    a, b = (train("cliff", episodes=50, seed=s, backend="numba") for s in (1, 2))
    assert not np.array_equal(a.returns, b.returns)


def test_numba_learns_frozenlake_8x8() -> None:
    env = gym.make("FrozenLake-v1", map_name="8x8", is_slippery=False)
    result = train(env, episodes=3000, gamma=0.99, seed=0, backend="numba")
    assert result.optimal
