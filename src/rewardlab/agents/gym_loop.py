"""Model-free training through ``env.step``, for Gymnasium envs whose model we cannot read."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from rewardlab.agents.config import TDConfig
from rewardlab.agents.exploration import epsilon_per_episode
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import training_rng
from rewardlab.engine import kernel
from rewardlab.errors import ConfigError
from rewardlab.limits import step_cap

_CODES = {
    "q_learning": kernel.Q_LEARNING,
    "sarsa": kernel.SARSA,
    "expected_sarsa": kernel.EXPECTED_SARSA,
    "double_q": kernel.DOUBLE_Q,
}


def train_by_stepping(
    env: Any,
    algo: str,
    config: TDConfig,
    *,
    seed: int,
    progress: Callable[[int, int], None] | None = None,
) -> TrainResult:
    """Train a TD learner by calling ``env.reset``/``env.step`` (backend ``gym-step``).

    The learner's decisions use the same random stream and helpers as the kernels, and
    the env is reset with seeds drawn from it, so a run is repeatable; for an env without
    randomness of its own the Q-table equals the kernel's for the same seed.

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
    if algo not in _CODES:
        raise ConfigError(f"{algo} needs the env's model; pick a TD learner", field="algo")
    code = _CODES[algo]
    rng = training_rng(seed)
    n_states, n_actions = int(env.observation_space.n), int(env.action_space.n)
    q = [config.q_init] * (n_states * n_actions)
    q2 = list(q)
    q_sum = [2 * config.q_init] * (n_states * n_actions)
    buf, cursor = [0.0] * kernel.RNG_BLOCK, [kernel.RNG_BLOCK]
    epsilons = epsilon_per_episode(config)
    softmax, tau = config.schedule == "softmax", config.temperature
    spec = getattr(env, "spec", None)
    cap = step_cap(config.max_steps, getattr(spec, "max_episode_steps", None))
    n = config.episodes
    returns, lengths = np.zeros(n), np.zeros(n, dtype=np.int64)
    successes, explored = np.zeros(n, dtype=bool), np.zeros(n, dtype=np.int64)
    env_seeds = np.random.SeedSequence(int(seed)).spawn(2)[1].generate_state(1)
    started = time.perf_counter()
    for episode in range(n):
        state, _ = env.reset(seed=int(env_seeds[0]) + episode)
        epsilon = float(epsilons[episode])
        behaviour = q_sum if code == kernel.DOUBLE_Q else q
        action, was_explored = -1, 0
        for _ in range(cap):
            # As in the kernel, an action is chosen only when a step will take it.
            if action < 0:
                action, was_explored = kernel.choose(
                    behaviour, state * n_actions, n_actions, epsilon, softmax, tau, buf, cursor, rng
                )
            explored[episode] += was_explored
            following, r, ended, truncated, info = env.step(action)
            returns[episode] += r
            lengths[episode] += 1
            index, base = state * n_actions + action, following * n_actions
            table, other = q, q2
            if code == kernel.DOUBLE_Q and kernel.uniform(buf, cursor, rng) >= 0.5:
                table, other = q2, q
            next_action, next_explored = -1, 0
            if ended:
                future = 0.0
            elif code == kernel.Q_LEARNING:
                future = kernel.best_value(q, base, n_actions)
            elif code == kernel.SARSA:
                next_action, next_explored = kernel.choose(
                    q, base, n_actions, epsilon, softmax, tau, buf, cursor, rng
                )
                future = q[base + next_action]
            elif code == kernel.EXPECTED_SARSA:
                future = kernel.expected_value(q, base, n_actions, epsilon, softmax, tau)
            else:
                future = other[base + kernel.greedy(table, base, n_actions, buf, cursor, rng)]
            target = r if ended else r + config.gamma * future
            table[index] += config.alpha * (target - table[index])
            if code == kernel.DOUBLE_Q:
                q_sum[index] = q[index] + q2[index]
            if ended:
                successes[episode] = info.get("event") == "goal" or r > 0
                break
            if truncated:
                break
            state = following
            action, was_explored = next_action, next_explored
        if progress is not None and (episode + 1) % max(1, n // 100) == 0:
            progress(episode + 1, n)
    table_q = np.asarray(q).reshape(n_states, n_actions)
    if code == kernel.DOUBLE_Q:
        table_q = (table_q + np.asarray(q2).reshape(n_states, n_actions)) / 2
    return TrainResult(
        algo=algo,
        config=config,
        seed=int(seed),
        backend="gym-step",
        seconds=time.perf_counter() - started,
        q=table_q,
        returns=returns,
        lengths=lengths,
        epsilons=epsilons,
        successes=successes,
        explored=explored,
        env_name=spec.id if spec is not None else type(env).__name__,
    )
