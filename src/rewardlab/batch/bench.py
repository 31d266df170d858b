"""Side-by-side speed figures, all measured in one process on one machine.

Three ways to run tabular Q-learning (α 0.1, γ 0.99, ε 0.1) on the same environments:

- ``usual``: the way most tutorials write it, a Python loop over Gymnasium's
  ``env.step`` with a NumPy Q-table and ties broken by ``rng.choice(np.flatnonzero(...))``;
- ``python``: rewardlab's kernel under CPython (``backend="python"``);
- ``numba``: the same kernel compiled (``backend="numba"``).

Each side runs its own number of episodes (the usual loop fewer, so the bench stays
short) and is reported in environment steps per second. Then many seeds over every core
against one core, and value iteration on open grids. Speed is measured, never asserted.
"""

from __future__ import annotations

import os
import platform
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from rewardlab.errors import ConfigError
from rewardlab.limits import step_cap

ALPHA, GAMMA, EPSILON = 0.1, 0.99, 0.1


@dataclass(frozen=True)
class Workload:
    """How much each side runs: episodes per environment, seeds, grid sides."""

    usual_episodes: int
    python_episodes: int
    numba_episodes: int
    maze_side: int
    maze_episodes_scale: float
    """Mazes have long episodes: their episode counts are the others' times this."""
    many_seeds: int
    many_episodes: int
    value_iteration_sides: tuple[int, ...]


WORKLOADS = {
    "full": Workload(2_000, 20_000, 200_000, 100, 0.05, 200, 20_000, (50, 200)),
    "tiny": Workload(5, 20, 50, 12, 1.0, 4, 50, (8,)),
}


def run_bench(size: str = "full") -> dict[str, Any]:
    """Measure every side and return the rows (the CLI prints them as a table).

    Args:
        size: ``full`` (the README's figures, about a minute) or ``tiny`` (seconds; for tests).

    Returns:
        ``machine``, ``size``, ``smoke`` (true for ``tiny``, whose figures mean nothing),
        ``learning`` (one row per environment: steps/s of each side and the
        ratios to the usual loop), ``many_seeds`` (1 worker against all cores),
        ``value_iteration`` (seconds per grid) and ``numba_start_seconds``.

    Raises:
        ConfigError: an unknown size.
    """
    if size not in WORKLOADS:
        raise ConfigError(
            f"unknown bench size {size!r}; choose one of {', '.join(WORKLOADS)}", field="size"
        )
    from rewardlab.engine import warm_up_seconds

    work = WORKLOADS[size]
    start_seconds = warm_up_seconds()
    learning = [_learning_row(name, env, work) for name, env in _environments(work)]
    return {
        "machine": machine(),
        "size": size,
        # Too few episodes for steady timings: a check that every side runs, not a measure.
        "smoke": size == "tiny",
        "numba_start_seconds": start_seconds,
        "learning": learning,
        "many_seeds": _many_seeds(work),
        "value_iteration": [_value_iteration_row(side) for side in work.value_iteration_sides],
    }


def machine() -> dict[str, Any]:
    """Where the figures were measured: cores, CPU model, Python."""
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            model = next(
                (line.split(":", 1)[1].strip() for line in info if line.startswith("model name")),
                model,
            )
    except OSError:
        pass
    return {"cores": os.cpu_count(), "cpu": model, "python": platform.python_version()}


def usual_q_learning(env: Any, episodes: int, *, max_steps: int, seed: int = 0) -> int:
    """Tutorial-style Q-learning over ``env.step``; returns the environment steps taken."""
    rng = np.random.default_rng(seed)
    n_actions = int(env.action_space.n)
    q = np.zeros((int(env.observation_space.n), n_actions))
    steps = 0
    for episode in range(episodes):
        state, _ = env.reset(seed=seed + episode)
        for _ in range(max_steps):
            if rng.random() < EPSILON:
                action = int(rng.integers(n_actions))
            else:
                action = int(rng.choice(np.flatnonzero(q[state] == q[state].max())))
            next_state, reward, terminated, truncated, _ = env.step(action)
            future = 0.0 if terminated else GAMMA * q[next_state].max()
            q[state, action] += ALPHA * (reward + future - q[state, action])
            steps += 1
            state = next_state
            if terminated or truncated:
                break
    return steps


def _environments(work: Workload) -> list[tuple[str, Any]]:
    import gymnasium as gym

    from rewardlab.envs.gym_adapter import TabularEnv
    from rewardlab.envs.mazes import generate_maze

    side = work.maze_side
    maze = generate_maze(side, side, seed=0, max_steps=20 * side)
    return [
        ("FrozenLake 8×8", gym.make("FrozenLake-v1", map_name="8x8", is_slippery=False)),
        ("CliffWalking", gym.make("CliffWalking-v1", max_episode_steps=500)),
        (f"maze {side}×{side}", TabularEnv(maze)),
    ]


def _learning_row(name: str, env: Any, work: Workload) -> dict[str, Any]:
    from rewardlab.agents.training import train
    from rewardlab.envs.convert import as_mdp

    scale = work.maze_episodes_scale if name.startswith("maze") else 1.0
    mdp = as_mdp(env)
    cap = step_cap(None, mdp.max_steps)
    row: dict[str, Any] = {"env": name, "states": mdp.n_states}
    episodes = max(1, int(work.usual_episodes * scale))
    started = time.perf_counter()
    steps = usual_q_learning(env, episodes, max_steps=cap)
    row["usual"] = steps / (time.perf_counter() - started)
    for backend, count in (("python", work.python_episodes), ("numba", work.numba_episodes)):
        result = train(
            mdp,
            algo="q_learning",
            episodes=max(1, int(count * scale)),
            alpha=ALPHA,
            gamma=GAMMA,
            epsilon=EPSILON,
            max_steps=cap,
            backend=backend,
        )
        row[backend] = result.steps / result.seconds
    row["python_ratio"] = row["python"] / row["usual"]
    row["numba_ratio"] = row["numba"] / row["usual"]
    return row


def _many_seeds(work: Workload) -> dict[str, Any]:
    import gymnasium as gym

    from rewardlab.batch.parallel import train_many

    env = gym.make("FrozenLake-v1", map_name="8x8", is_slippery=False)
    settings: dict[str, Any] = {
        "algo": "q_learning",
        "episodes": work.many_episodes,
        "alpha": ALPHA,
        "gamma": GAMMA,
        "epsilon": EPSILON,
        "backend": "numba",
    }
    seeds = range(work.many_seeds)
    # An untimed round first, so neither side pays for first-touch memory or loading.
    train_many(env, seeds=range(2), workers=1, **settings)
    one = train_many(env, seeds=seeds, workers=1, **settings)
    every = train_many(env, seeds=seeds, **settings)
    return {
        "env": "FrozenLake 8×8",
        "seeds": work.many_seeds,
        "workers": every.workers,
        "one_worker_steps_per_second": one.steps / one.seconds,
        "all_workers_steps_per_second": every.steps / every.seconds,
        "speedup": one.seconds / every.seconds,
    }


def _value_iteration_row(side: int) -> dict[str, Any]:
    from rewardlab.envs.gridworld import GridWorld
    from rewardlab.planning.value_iteration import value_iteration

    rows = ["S" + "." * (side - 1), *["." * side] * (side - 2), "." * (side - 1) + "G"]
    mdp = GridWorld.from_text("\n".join(rows)).mdp()
    started = time.perf_counter()
    plan = value_iteration(mdp, gamma=0.9)
    return {
        "grid": f"{side}×{side}",
        "states": mdp.n_states,
        "sweeps": plan.iterations,
        "seconds": time.perf_counter() - started,
    }


__all__ = ["WORKLOADS", "machine", "run_bench", "usual_q_learning"]
