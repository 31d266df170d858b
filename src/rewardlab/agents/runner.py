"""Run the TD kernel on a TabularMDP: prepare its inputs, pick the engine, package the result."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from rewardlab.agents.config import TDConfig
from rewardlab.agents.exploration import epsilon_per_episode
from rewardlab.agents.result import TrainResult
from rewardlab.engine import kernel
from rewardlab.envs.mdp import Event, TabularMDP
from rewardlab.errors import ConfigError
from rewardlab.limits import step_cap

BACKENDS = ("auto", "python", "numba")
NUMBA_THRESHOLD_STEPS = 2_000_000
"""Above this many possible steps (episodes × step cap) ``auto`` picks numba: its ~0.5 s
start-up is then cheaper than CPython's ~1 µs a step."""


def training_rng(seed: int) -> np.random.Generator:
    """The generator a run draws from: the first child of ``SeedSequence(seed)``."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ConfigError(f"seed must be a whole number ≥ 0, got {seed!r}", field="seed")
    return np.random.default_rng(np.random.SeedSequence(int(seed)).spawn(2)[0])


def pick_backend(backend: str, mdp: TabularMDP, config: TDConfig) -> str:
    """Resolve ``auto`` by the size of the job; check the name otherwise."""
    if backend not in BACKENDS:
        raise ConfigError(
            f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}", field="backend"
        )
    if backend != "auto":
        return backend
    from rewardlab.engine import numba_available

    big = config.episodes * step_cap(config.max_steps, mdp.max_steps) > NUMBA_THRESHOLD_STEPS
    return "numba" if big and numba_available() else "python"


def kernel_inputs(
    algo: int, mdp: TabularMDP, config: TDConfig, rng: np.random.Generator, trace: int
) -> dict[str, Any]:
    """Every argument of :func:`rewardlab.engine.kernel.td_kernel`, as NumPy arrays and scalars."""
    n_pairs = mdp.n_states * mdp.n_actions
    n = config.episodes
    q = np.full(n_pairs * (3 if algo == kernel.DOUBLE_Q else 1), config.q_init)
    if algo == kernel.DOUBLE_Q:
        q[2 * n_pairs :] = 2 * config.q_init
    return {
        "algo": algo,
        "next_state": mdp.next_state.ravel(),
        "cum_prob": np.cumsum(mdp.prob, axis=2).ravel(),
        "reward": mdp.reward.ravel(),
        "terminated": mdp.terminated.ravel(),
        "goal": mdp.goal.ravel(),
        "n_states": mdp.n_states,
        "n_actions": mdp.n_actions,
        "n_outcomes": mdp.n_outcomes,
        "start_state": mdp.start_state if mdp.start.max() == 1.0 else -1,
        "start_cum": np.cumsum(mdp.start),
        "q": q,
        "epsilons": epsilon_per_episode(config),
        "softmax": config.schedule == "softmax",
        "temperature": config.temperature,
        "alpha": config.alpha,
        "gamma": config.gamma,
        "max_steps": step_cap(config.max_steps, mdp.max_steps),
        "buf": np.zeros(kernel.RNG_BLOCK),
        "at": kernel.RNG_BLOCK,
        "rng": rng,
        "returns": np.zeros(n),
        "lengths": np.zeros(n, dtype=np.int64),
        "successes": np.zeros(n, dtype=np.bool_),
        "explored": np.zeros(n, dtype=np.int64),
        "trace_ints": np.zeros(trace * kernel.TRACE_INTS, dtype=np.int64),
        "trace_floats": np.zeros(trace * kernel.TRACE_FLOATS),
        "first_episode": 0,
    }


PER_EPISODE = ("epsilons", "returns", "lengths", "successes", "explored")
"""Kernel inputs with one entry per episode: these are cut into chunks for progress reports."""
PROGRESS_CHUNKS = 100


def run_td(
    algo: int,
    name: str,
    mdp: TabularMDP,
    config: TDConfig,
    *,
    seed: int,
    backend: str = "auto",
    trace: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> TrainResult:
    """Train one of the TD learners of :mod:`rewardlab.engine.kernel` on ``mdp``.

    ``seconds`` times the training loop only: the numba kernel is compiled (or loaded
    from numba's cache) before the clock starts. With ``progress``, the episodes run in
    about a hundred chunks and ``progress(done, total)`` is called after each; the
    kernel hands back its place in the random stream, so the result is the same bytes.
    """
    engine = pick_backend(backend, mdp, config)
    rng = training_rng(seed)
    if isinstance(trace, bool) or not isinstance(trace, int) or trace < 0:
        raise ConfigError(f"trace must be a whole number ≥ 0, got {trace!r}", field="trace")
    inputs = kernel_inputs(algo, mdp, config, rng, trace)
    if engine == "python":
        # CPython indexes lists several times faster than NumPy arrays.
        inputs = {
            key: value.tolist() if isinstance(value, np.ndarray) else value
            for key, value in inputs.items()
        }
        run: Any = kernel.td_kernel
    else:
        from rewardlab.engine import numba_td_kernel

        run = numba_td_kernel()
    started = time.perf_counter()
    recorded = _run_in_chunks(run, inputs, config.episodes, progress)
    seconds = time.perf_counter() - started
    n_states, n_actions = mdp.n_states, mdp.n_actions
    tables = np.asarray(inputs["q"], dtype=np.float64).reshape(-1, n_states, n_actions)
    # Double Q's estimate is the mean of its two tables (the third one is their sum).
    q = tables[0] if algo != kernel.DOUBLE_Q else (tables[0] + tables[1]) / 2
    return TrainResult(
        algo=name,
        config=config,
        seed=int(seed),
        backend=engine,
        seconds=seconds,
        q=q,
        returns=np.asarray(inputs["returns"], dtype=np.float64),
        lengths=np.asarray(inputs["lengths"], dtype=np.int64),
        epsilons=np.asarray(inputs["epsilons"], dtype=np.float64),
        successes=np.asarray(inputs["successes"], dtype=np.bool_),
        explored=np.asarray(inputs["explored"], dtype=np.int64),
        mdp=mdp,
        env_name=mdp.name,
        trace=_trace_records(mdp, inputs, int(recorded), config),
    )


def _run_in_chunks(
    run: Any, inputs: dict[str, Any], episodes: int, progress: Callable[[int, int], None] | None
) -> int:
    """Run the kernel over all episodes, in chunks when someone is watching the progress."""
    if progress is None:
        recorded, _ = run(**inputs)
        return int(recorded)
    size = max(1, -(-episodes // PROGRESS_CHUNKS))
    recorded = 0
    for start in range(0, episodes, size):
        stop = min(episodes, start + size)
        chunk = dict(inputs, first_episode=start)
        for key in PER_EPISODE:
            chunk[key] = inputs[key][start:stop]
        # Later chunks record into what is left of the trace buffers.
        chunk["trace_ints"] = inputs["trace_ints"][recorded * kernel.TRACE_INTS :]
        chunk["trace_floats"] = inputs["trace_floats"][recorded * kernel.TRACE_FLOATS :]
        added, inputs["at"] = run(**chunk)
        # Python lists are sliced by copy (NumPy arrays by view): write the chunk back.
        for key in (*PER_EPISODE, "trace_ints", "trace_floats"):
            offset = {
                "trace_ints": recorded * kernel.TRACE_INTS,
                "trace_floats": recorded * kernel.TRACE_FLOATS,
            }.get(key, start)
            inputs[key][offset : offset + len(chunk[key])] = chunk[key]
        recorded += int(added)
        progress(stop, episodes)
    return recorded


def _trace_records(
    mdp: TabularMDP, arrays: dict[str, Any], recorded: int, config: TDConfig
) -> list[dict[str, Any]]:
    ints = np.asarray(arrays["trace_ints"], dtype=np.int64).reshape(-1, kernel.TRACE_INTS)
    floats = np.asarray(arrays["trace_floats"], dtype=np.float64).reshape(-1, kernel.TRACE_FLOATS)
    records = []
    for row in range(recorded):
        episode, step, state, action, next_state, ended, explored, k = (int(x) for x in ints[row])
        reward, old_q, future, target, new_q = (float(x) for x in floats[row])
        event = Event(int(mdp.event[state, action, k])).label if mdp.event is not None else ""
        records.append(
            {
                "episode": episode,
                "step": step,
                "state": state,
                "action": action,
                "reward": reward,
                "next_state": next_state,
                "terminated": bool(ended),
                "old_q": old_q,
                "future": future,
                "target": target,
                "new_q": new_q,
                "alpha": config.alpha,
                "gamma": config.gamma,
                "explored": bool(explored),
                "event": event,
            }
        )
    return records
