"""First-visit Monte Carlo control with ε-soft policies (Sutton & Barto §5.4)."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from rewardlab.agents.config import TDConfig
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import learner_settings, pick_backend, training_rng
from rewardlab.engine import kernel
from rewardlab.engine.arrays import as_lists, world_arrays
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
    n_actions = mdp.n_actions
    world = as_lists(world_arrays(mdp))
    # Monte Carlo has no kernel code (−1): it reads only the exploration settings and the cap.
    settings = learner_settings(-1, config, step_cap(config.max_steps, mdp.max_steps))
    q = [config.q_init] * (mdp.n_states * n_actions)
    buf, at = [0.0] * kernel.RNG_BLOCK, kernel.RNG_BLOCK
    low = kernel.RNG_BLOCK - kernel.DRAWS_PER_STEP
    n = config.episodes
    returns, lengths = np.zeros(n), np.zeros(n, dtype=np.int64)
    successes, explored = np.zeros(n, dtype=bool), np.zeros(n, dtype=np.int64)
    started = time.perf_counter()
    for episode in range(n):
        if at > low:
            at = kernel.top_up(buf, at, rng)
        state, at = kernel.draw_start(world.start_state, world.start_cum, world.n_states, buf, at)
        visited: list[tuple[int, float]] = []
        for _ in range(settings.max_steps):
            if at > low:
                at = kernel.top_up(buf, at, rng)
            action, was_explored, at = kernel.pick_action(
                q,
                state * n_actions,
                n_actions,
                settings.epsilons[episode],
                settings.softmax,
                settings.temperature,
                buf,
                at,
            )
            explored[episode] += was_explored
            outcome = (state * n_actions + action) * world.n_outcomes
            k, at = kernel.draw_outcome(world.cum_prob, outcome, world.n_outcomes, buf, at)
            visited.append((state * n_actions + action, world.reward[outcome + k]))
            if world.terminated[outcome + k]:
                successes[episode] = world.goal[outcome + k]
                break
            state = world.next_state[outcome + k]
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
        epsilons=np.asarray(settings.epsilons, dtype=np.float64),
        successes=successes,
        explored=explored,
        mdp=mdp,
        env_name=mdp.name,
    )
