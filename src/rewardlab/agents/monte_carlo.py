"""First-visit Monte Carlo control with ε-soft policies (Sutton & Barto §5.4)."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from rewardlab.agents.config import TDConfig
from rewardlab.agents.exploration import epsilon_per_episode
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import pick_backend, training_rng
from rewardlab.engine import kernel
from rewardlab.envs.mdp import TabularMDP
from rewardlab.errors import ConfigError
from rewardlab.limits import step_cap


def monte_carlo(
    mdp: TabularMDP,
    config: TDConfig | None = None,
    *,
    seed: int = 0,
    backend: str = "auto",
    progress: Callable[[int, int], None] | None = None,
) -> TrainResult:
    """First-visit Monte Carlo control (Sutton & Barto §5.4).

    Play a whole episode ε-greedily, then for the first visit of each (s, a) move Q toward
    the return that followed it: ``Q(s,a) ← Q(s,a) + α [G − Q(s,a)]``. No bootstrapping:
    it waits for the real outcome, so it needs episodes that end; an episode cut off by
    the step cap still updates, with the return it had collected by then.

    Args:
        mdp: the environment's model.
        config: hyper-parameters; α is the step toward each return.
        seed: the same seed gives a bit-identical Q-table.
        backend: ``auto`` or ``python`` (Monte Carlo has no numba kernel).
        progress: called as ``progress(episodes_done, episodes)`` while training.

    Returns:
        The learned Q-table and the per-episode curves (``backend`` is ``python``).
    """
    config = config or TDConfig()
    if pick_backend(backend, mdp, config) == "numba" and backend == "numba":
        raise ConfigError(
            "Monte Carlo runs in Python only; use --backend auto or python", field="backend"
        )
    rng = training_rng(seed)
    n_actions, n_outcomes = mdp.n_actions, mdp.n_outcomes
    q = [config.q_init] * (mdp.n_states * n_actions)
    next_state = mdp.next_state.ravel().tolist()
    cum_prob = np.cumsum(mdp.prob, axis=2).ravel().tolist()
    reward = mdp.reward.ravel().tolist()
    terminated = mdp.terminated.ravel().tolist()
    goal = mdp.goal.ravel().tolist()
    start_cum = np.cumsum(mdp.start).tolist()
    buf, cursor = [0.0] * kernel.RNG_BLOCK, [kernel.RNG_BLOCK]
    epsilons = epsilon_per_episode(config)
    n = config.episodes
    returns, lengths = np.zeros(n), np.zeros(n, dtype=np.int64)
    successes, explored = np.zeros(n, dtype=bool), np.zeros(n, dtype=np.int64)
    softmax = config.schedule == "softmax"
    cap = step_cap(config.max_steps, mdp.max_steps)
    started = time.perf_counter()
    for episode in range(n):
        u = kernel.uniform(buf, cursor, rng)
        state = next(s for s, c in enumerate(start_cum) if u < c or s == len(start_cum) - 1)
        visited: list[tuple[int, float]] = []
        for _ in range(cap):
            action, was_explored = kernel.choose(
                q,
                state * n_actions,
                n_actions,
                float(epsilons[episode]),
                softmax,
                config.temperature,
                buf,
                cursor,
                rng,
            )
            explored[episode] += was_explored
            outcome = (state * n_actions + action) * n_outcomes
            k = 0
            if n_outcomes > 1:
                u = kernel.uniform(buf, cursor, rng)
                while k < n_outcomes - 1 and u >= cum_prob[outcome + k]:
                    k += 1
            visited.append((state * n_actions + action, reward[outcome + k]))
            if terminated[outcome + k]:
                successes[episode] = goal[outcome + k]
                break
            state = next_state[outcome + k]
        g = 0.0
        first_visit_returns: dict[int, float] = {}
        for index, r in reversed(visited):
            g = r + config.gamma * g
            first_visit_returns[index] = g  # overwritten until the earliest visit remains
        for index, g_first in first_visit_returns.items():
            q[index] += config.alpha * (g_first - q[index])
        returns[episode] = sum(r for _, r in visited)
        lengths[episode] = len(visited)
        if progress is not None and (episode + 1) % max(1, n // 100) == 0:
            progress(episode + 1, n)
    return TrainResult(
        algo="monte_carlo",
        config=config,
        seed=int(seed),
        backend="python",
        seconds=time.perf_counter() - started,
        q=np.asarray(q).reshape(mdp.n_states, n_actions),
        returns=returns,
        lengths=lengths,
        epsilons=epsilons,
        successes=successes,
        explored=explored,
        mdp=mdp,
        env_name=mdp.name,
    )
