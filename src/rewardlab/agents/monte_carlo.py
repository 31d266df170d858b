"""First-visit Monte Carlo control with ε-soft policies (Sutton & Barto §5.4)."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from rewardlab.agents.config import TDConfig
from rewardlab.agents.learners import LEARNERS
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import (
    Checkpoints,
    learner_settings,
    pick_backend,
    trace_records,
    training_rng,
)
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
    trace: int = 0,
    trace_from: int = 0,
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
        trace: record the first ``trace`` updates (in the order of the visits they value).
        trace_from: start recording them at this episode (0-based).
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
    cap = step_cap(config.max_steps, mdp.max_steps)
    settings = learner_settings(-1, config, cap)
    q = [config.q_init] * (mdp.n_states * n_actions)
    buf, at = [0.0] * kernel.RNG_BLOCK, kernel.RNG_BLOCK
    low = kernel.RNG_BLOCK - kernel.DRAWS_PER_STEP
    n = config.episodes
    returns, lengths = np.zeros(n), np.zeros(n, dtype=np.int64)
    endings, explored = np.zeros(n, dtype=np.int8), np.zeros(n, dtype=np.int64)
    checkpoints = Checkpoints(mdp, n, cap)
    rows: list[tuple[list[int], list[float]]] = []
    trace_q: NDArray[np.float64] | None = None
    aside = 0.0
    started = time.perf_counter()
    for episode in range(n):
        if checkpoints.wants(episode) or (episode == trace_from and trace):
            paused = time.perf_counter()
            table = np.asarray(q).reshape(mdp.n_states, n_actions)
            checkpoints.take(episode, table)
            if episode == trace_from:
                trace_q = table.copy()
            aside += time.perf_counter() - paused
        if at > low:
            at = kernel.top_up(buf, at, rng)
        state, at = kernel.draw_start(world.start_state, world.start_cum, world.n_states, buf, at)
        visited: list[tuple[int, float, int, int, int, int]] = []
        """Each step: (s·A + a, reward, next state, ended, how chosen, outcome k)."""
        for _ in range(settings.max_steps):
            if at > low:
                at = kernel.top_up(buf, at, rng)
            action, choice, at = kernel.pick_action(
                q,
                state * n_actions,
                n_actions,
                settings.epsilons[episode],
                settings.softmax,
                settings.temperature,
                buf,
                at,
            )
            explored[episode] += choice != kernel.GREEDY
            outcome = (state * n_actions + action) * world.n_outcomes
            k, at = kernel.draw_outcome(world.cum_prob, outcome, world.n_outcomes, buf, at)
            ended = world.terminated[outcome + k]
            following = world.next_state[outcome + k]
            visited.append(
                (state * n_actions + action, world.reward[outcome + k], following, ended, choice, k)
            )
            if ended:
                endings[episode] = world.ending[outcome + k]
                break
            state = following
        g = 0.0
        first_visit_returns: dict[int, tuple[float, int]] = {}
        for step in range(len(visited) - 1, -1, -1):
            g = visited[step][1] + config.gamma * g
            first_visit_returns[visited[step][0]] = (g, step)  # the earliest visit remains
        recording = episode >= trace_from and len(rows) < trace
        for index, (g_first, step) in sorted(first_visit_returns.items(), key=lambda i: i[1][1]):
            old = q[index]
            q[index] += config.alpha * (g_first - old)
            if recording and len(rows) < trace:
                _, r, following, ended, choice, k = visited[step]
                state, action = divmod(index, n_actions)
                ints = [episode, step, state, action, following, int(ended), choice, k, -1, 0, 0]
                rows.append((ints, [r, old, 0.0, g_first, q[index]]))
        returns[episode] = sum(step[1] for step in visited)
        lengths[episode] = len(visited)
        if progress is not None and (episode + 1) % max(1, n // 100) == 0:
            paused = time.perf_counter()
            progress(episode + 1, n)
            aside += time.perf_counter() - paused
    seconds = time.perf_counter() - started - aside
    q_table = np.asarray(q).reshape(mdp.n_states, n_actions)
    checkpoints.take(n, q_table)
    learner = LEARNERS["monte_carlo"]
    tables = None if trace_q is None else trace_q.ravel()
    return TrainResult(
        algo="monte_carlo",
        config=config,
        seed=int(seed),
        backend="python",
        seconds=seconds,
        q=q_table,
        returns=returns,
        lengths=lengths,
        epsilons=np.asarray(settings.epsilons, dtype=np.float64),
        endings=endings,
        explored=explored,
        mdp=mdp,
        env_name=mdp.name,
        trace=trace_records(
            mdp, learner, config, rows, tables, np.asarray(settings.epsilons, dtype=np.float64)
        ),
        trace_q=trace_q,
        greedy=checkpoints.curve(),
        late_q=checkpoints.late_q,
    )
