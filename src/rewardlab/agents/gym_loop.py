"""Model-free training through ``env.step``, for Gymnasium envs whose model we cannot read."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from rewardlab.agents.config import TDConfig
from rewardlab.agents.learners import Learner
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import learner_settings, training_rng
from rewardlab.engine import kernel
from rewardlab.engine.arrays import as_lists, run_arrays
from rewardlab.envs.mdp import best_endings
from rewardlab.errors import ConfigError
from rewardlab.limits import step_cap


def train_by_stepping(
    env: Any,
    learner: Learner,
    config: TDConfig,
    *,
    seed: int,
    progress: Callable[[int, int], None] | None = None,
) -> TrainResult:
    """Train a TD learner by calling ``env.reset``/``env.step`` (backend ``gym-step``).

    Each step uses the kernel's own helpers (:func:`~rewardlab.engine.kernel.pick_action`
    and :func:`~rewardlab.engine.kernel.td_update`) on the same random stream, and the env
    is reset with seeds drawn from the run's seed, so a run is repeatable; for an env
    without randomness of its own the Q-table equals the kernel's for the same seed.

    Without a model nobody says which ends are goals, so success is judged from what the
    episodes show: ``info["is_success"]`` or ``info["event"] == "goal"`` when the env
    reports them, else :func:`~rewardlab.envs.mdp.best_endings` over the ends this run
    saw (the best-paying way to end counts, as for a model without labels). That is right
    for FrozenLake, CliffWalking and Taxi once the goal has been reached at least once.

    Raises:
        ConfigError: the env's spaces are not discrete, or the algorithm needs a model.
    """
    from gymnasium import spaces

    if not isinstance(env.observation_space, spaces.Discrete) or not isinstance(
        env.action_space, spaces.Discrete
    ):
        raise ConfigError(
            "tabular learners need Discrete observation and action spaces; "
            f"got {env.observation_space} and {env.action_space}",
            field="env",
        )
    if learner.kernel is None:
        raise ConfigError(f"{learner.label} needs the env's model; pick a TD learner", field="algo")
    code = learner.kernel
    rng = training_rng(seed)
    n_states, n_actions = int(env.observation_space.n), int(env.action_space.n)
    n_pairs = n_states * n_actions
    spec = getattr(env, "spec", None)
    cap = step_cap(config.max_steps, getattr(spec, "max_episode_steps", None))
    settings = learner_settings(code, config, cap)
    n = config.episodes
    run = as_lists(run_arrays(code, n_states, n_actions, n, q_init=config.q_init, trace=0))
    q, buf, at = run.q, run.buf, kernel.RNG_BLOCK
    low = kernel.RNG_BLOCK - kernel.DRAWS_PER_STEP
    behaviour = 2 * n_pairs if code == kernel.DOUBLE_Q else 0
    returns, lengths = np.zeros(n), np.zeros(n, dtype=np.int64)
    explored = np.zeros(n, dtype=np.int64)
    end_reward = np.full(n, math.nan)
    """The reward of each episode's terminating step (NaN: cut off by the step cap)."""
    reported: list[bool | None] = [None] * n
    env_seeds = np.random.SeedSequence(int(seed)).spawn(2)[1].generate_state(1)
    started = time.perf_counter()
    for episode in range(n):
        state, _ = env.reset(seed=int(env_seeds[0]) + episode)
        epsilon = float(settings.epsilons[episode])
        action, was_explored = -1, 0
        for _ in range(cap):
            if at > low:
                at = kernel.top_up(buf, at, rng)
            # As in the kernel, an action is chosen only when a step will take it.
            if action < 0:
                action, was_explored, at = kernel.pick_action(
                    q,
                    behaviour + state * n_actions,
                    n_actions,
                    epsilon,
                    settings.softmax,
                    settings.temperature,
                    buf,
                    at,
                )
            explored[episode] += was_explored
            following, r, ended, truncated, info = env.step(action)
            returns[episode] += r
            lengths[episode] += 1
            *_, action, was_explored, at = kernel.td_update(
                code,
                q,
                n_pairs,
                state * n_actions + action,
                float(r),
                bool(ended),
                int(following) * n_actions,
                n_actions,
                epsilon,
                settings.softmax,
                settings.temperature,
                settings.alpha,
                settings.gamma,
                buf,
                at,
            )
            if ended:
                end_reward[episode] = r
                reported[episode] = _reported_success(info)
                break
            if truncated:
                break
            state = int(following)
        if progress is not None and (episode + 1) % max(1, n // 100) == 0:
            progress(episode + 1, n)
    tables = np.asarray(q).reshape(-1, n_states, n_actions)
    table_q = tables[0] if code != kernel.DOUBLE_Q else (tables[0] + tables[1]) / 2
    return TrainResult(
        algo=learner.name,
        config=config,
        seed=int(seed),
        backend="gym-step",
        seconds=time.perf_counter() - started,
        q=table_q,
        returns=returns,
        lengths=lengths,
        epsilons=np.asarray(settings.epsilons, dtype=np.float64),
        successes=episode_successes(end_reward, reported),
        explored=explored,
        env_name=spec.id if spec is not None else type(env).__name__,
    )


def episode_successes(
    end_reward: np.ndarray[Any, np.dtype[np.float64]], reported: list[bool | None]
) -> np.ndarray[Any, np.dtype[np.bool_]]:
    """Which episodes reached a goal: as the env reported, else by :func:`best_endings`.

    ``end_reward`` is the reward of each episode's terminating step (NaN where the step
    cap cut it off: never a success); ``reported`` is the env's own verdict, if it gave one.
    """
    ended = ~np.isnan(end_reward)
    judged = best_endings(np.nan_to_num(end_reward), ended)
    told = np.array([flag is not None for flag in reported], dtype=bool)
    said = np.array([bool(flag) for flag in reported], dtype=bool)
    success: np.ndarray[Any, np.dtype[np.bool_]] = np.where(told, said, judged) & ended
    return success


def _reported_success(info: dict[str, Any]) -> bool | None:
    """The env's own word on whether this end is a goal, if it says."""
    if "is_success" in info:
        return bool(info["is_success"])
    if "event" in info:
        return bool(info["event"] == "goal")
    return None
