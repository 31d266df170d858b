"""``rewardlab.train``: one entry point for every learner and every kind of environment.

(The module is ``training`` so that ``rewardlab.agents.train`` is always the function.)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from rewardlab.agents.config import TDConfig
from rewardlab.agents.learners import learner
from rewardlab.agents.result import TrainResult
from rewardlab.envs.convert import as_mdp, has_model
from rewardlab.errors import ConfigError

if TYPE_CHECKING:
    from rewardlab.agents.runner import Snapshot


def train(
    env: Any = "chapter",
    *,
    algo: str = "q_learning",
    episodes: int = 500,
    seed: int = 0,
    alpha: float = 0.1,
    gamma: float = 0.9,
    epsilon: float = 0.1,
    schedule: str = "constant",
    epsilon_min: float = 0.01,
    decay_fraction: float = 0.8,
    temperature: float = 1.0,
    max_steps: int | None = None,
    q_init: float = 0.0,
    backend: str = "auto",
    trace: int = 0,
    trace_from: int = 0,
    progress: Callable[[int, int], None] | None = None,
    watch: Callable[[Snapshot], None] | None = None,
) -> TrainResult:
    """Train a tabular learner and return its Q-table, curves and verdicts.

    Args:
        env: a map name or path, a rewardlab world, a ``TabularMDP``, or a Gymnasium env
            with discrete spaces. Envs with a known model (ours, or toy-text ones with a
            ``P`` table such as FrozenLake, CliffWalking, Taxi) run on the fast kernels;
            any other discrete env trains through its own ``env.step`` loop.
        algo: a learner of the learner table (:mod:`rewardlab.agents.learners`), in any
            of its spellings: ``q_learning``, ``Q-learning``, ``sarsa``, ``double-q``, …
        episodes, alpha, gamma, epsilon, schedule, epsilon_min, decay_fraction,
            temperature, max_steps, q_init: see :class:`TDConfig`.
        seed: the same seed gives a bit-identical result; no global random state is used.
        backend: ``auto`` (by job size), ``python`` or ``numba``.
        trace: record the first ``trace`` single updates with their arithmetic.
        trace_from: start recording them at this episode (0-based) instead of the first;
            the result's ``trace_q`` is the Q-table just before them.
        progress: called as ``progress(episodes_done, episodes)`` during training (for
            progress bars); the result is the same with or without it.
        watch: called about a hundred times during training with a
            :class:`~rewardlab.agents.runner.Snapshot` (episodes done, Q-table, returns so
            far), to draw the learning as it happens; TD learners on a known model only.
            The result is the same with or without it.

    Returns:
        A :class:`TrainResult`.

    Raises:
        ConfigError: a hyper-parameter out of range, or an unknown algorithm or backend.
    """
    chosen = learner(algo)
    config = TDConfig(
        episodes=episodes,
        alpha=alpha,
        gamma=gamma,
        epsilon=epsilon,
        schedule=schedule,
        epsilon_min=epsilon_min,
        decay_fraction=decay_fraction,
        temperature=temperature,
        max_steps=max_steps,
        q_init=q_init,
    )
    from rewardlab.agents.runner import check_trace

    # Every learner, not only the TD ones that record a trace: a request names a real episode.
    check_trace(trace, trace_from, config.episodes)
    world = None
    if isinstance(env, str):
        from rewardlab.envs.maps import load_map

        env = load_map(env)
    if callable(getattr(env, "mdp", None)):
        world = env
    if watch is not None and (chosen.kernel is None or (not has_model(env) and world is None)):
        why = (
            f"{chosen.name} is not a TD learner"
            if chosen.kernel is None
            else "this env has no model (it trains through env.step)"
        )
        raise ConfigError(
            f"watch follows the TD kernel's Q-table, but {why}; train without watch",
            field="watch",
        )
    if not has_model(env) and world is None:
        from rewardlab.agents.gym_loop import train_by_stepping

        return train_by_stepping(env, chosen, config, seed=seed, progress=progress)
    mdp = as_mdp(env)
    if chosen.kernel is None:
        from rewardlab.agents.monte_carlo import monte_carlo

        result = monte_carlo(
            mdp,
            config,
            seed=seed,
            backend=backend,
            trace=trace,
            trace_from=trace_from,
            progress=progress,
        )
    else:
        from rewardlab.agents.runner import run_td

        result = run_td(
            chosen,
            mdp,
            config,
            seed=seed,
            backend=backend,
            trace=trace,
            trace_from=trace_from,
            progress=progress,
            watch=watch,
        )
    if world is None and hasattr(getattr(env, "unwrapped", None), "world"):
        world = env.unwrapped.world
    if world is not None:
        from dataclasses import replace

        result = replace(result, world=world)
    return result
