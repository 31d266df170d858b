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
from rewardlab.envs.mdp import Ending, endings_by_reward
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

    Without a model nobody says how each episode ended, so it is judged from what the
    episodes show: ``info["ending"]`` (rewardlab's envs), ``info["is_success"]`` or
    ``info["event"]`` when the env reports them, else
    :func:`~rewardlab.envs.mdp.endings_by_reward` over the ends this run saw (the
    best-paying way to end is the goal, as for a model without labels). That is right for
    FrozenLake, CliffWalking and Taxi once the goal has been reached at least once.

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
    reported: list[int | None] = [None] * n
    env_seeds = np.random.SeedSequence(int(seed)).spawn(2)[1].generate_state(1)
    started = time.perf_counter()
    for episode in range(n):
        state, _ = env.reset(seed=int(env_seeds[0]) + episode)
        epsilon = float(settings.epsilons[episode])
        action, choice = -1, kernel.GREEDY
        for _ in range(cap):
            if at > low:
                at = kernel.top_up(buf, at, rng)
            # As in the kernel, an action is chosen only when a step will take it.
            if action < 0:
                action, choice, at = kernel.pick_action(
                    q,
                    behaviour + state * n_actions,
                    n_actions,
                    epsilon,
                    settings.softmax,
                    settings.temperature,
                    buf,
                    at,
                )
            explored[episode] += choice != kernel.GREEDY
            following, r, ended, truncated, info = env.step(action)
            returns[episode] += r
            lengths[episode] += 1
            _, _, _, _, action, choice, _, _, at = kernel.td_update(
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
                reported[episode] = _reported_ending(info)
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
        endings=episode_endings(end_reward, reported),
        explored=explored,
        env_name=spec.id if spec is not None else type(env).__name__,
    )


NOT_THE_GOAL = -1
"""What ``_reported_ending`` gives when the env says an ending is no success but not which
ending it is (``info["is_success"]`` False): the rewards decide, never as the goal."""


def episode_endings(
    end_reward: np.ndarray[Any, np.dtype[np.float64]], reported: list[int | None]
) -> np.ndarray[Any, np.dtype[np.int8]]:
    """How each episode ended: as the env reported, else by :func:`endings_by_reward`.

    ``end_reward`` is the reward of each episode's terminating step (NaN where the step
    cap cut it off: the time limit); ``reported`` is the env's own word, if it gave one.
    """
    ended = ~np.isnan(end_reward)
    rewards = np.nan_to_num(end_reward)
    codes = endings_by_reward(rewards, ended)
    for episode, word in enumerate(reported):
        if word is None or not ended[episode]:
            continue
        if word == NOT_THE_GOAL:
            if codes[episode] == Ending.GOAL:
                codes[episode] = Ending.SMALL_GOAL if rewards[episode] > 0 else Ending.DANGER
        else:
            codes[episode] = word
    return codes


def _reported_ending(info: dict[str, Any]) -> int | None:
    """The env's own word on how this episode ended, if it says: rewardlab's
    ``info["ending"]``, else ``info["is_success"]`` (the goal, or :data:`NOT_THE_GOAL`),
    else an ``info["event"]`` of ``goal``, ``small_goal`` or ``danger``."""
    labels = {ending.label: ending for ending in Ending if ending is not Ending.TIME_LIMIT}
    if info.get("ending") in labels:
        return int(labels[info["ending"]])
    if "is_success" in info:
        return int(Ending.GOAL) if info["is_success"] else NOT_THE_GOAL
    ending = labels.get(str(info.get("event")))
    return None if ending is None else int(ending)
