"""Run the TD kernel on a TabularMDP: prepare its inputs, pick the engine, package the result."""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from rewardlab.agents.config import TDConfig
from rewardlab.agents.exploration import epsilon_per_episode
from rewardlab.agents.learners import Learner
from rewardlab.agents.result import TrainResult
from rewardlab.checks import whole
from rewardlab.engine import kernel
from rewardlab.engine.arrays import as_lists, run_arrays, world_arrays
from rewardlab.envs.mdp import Event, TabularMDP
from rewardlab.errors import ConfigError
from rewardlab.limits import step_cap

BACKENDS = ("auto", "python", "numba")
NUMBA_THRESHOLD_STEPS = 2_000_000
"""Above this many possible steps (episodes × step cap) ``auto`` picks numba: its ~0.5 s
start-up is then cheaper than CPython's ~1 µs a step."""


class Snapshot(NamedTuple):
    """A run as it stands after ``done`` of its ``total`` episodes (``train(watch=…)``)."""

    done: int
    total: int
    q: NDArray[np.float64]
    """The Q-table now (a copy: the run goes on without changing it)."""
    returns: NDArray[np.float64]
    """The return of each episode so far."""
    successes: NDArray[np.bool_]


def check_trace(trace: int, trace_from: int, episodes: int) -> None:
    """``trace`` updates are a count, and ``trace_from`` an episode of the run."""
    whole(trace, "trace", 0)
    whole(trace_from, "trace_from", 0)
    if trace_from >= max(1, episodes):
        raise ConfigError(
            f"trace_from must be an episode of the run, 0 to {episodes - 1}; got {trace_from}",
            field="trace_from",
        )


def training_rng(seed: int) -> np.random.Generator:
    """The generator a run draws from: the first child of ``SeedSequence(seed)``."""
    return np.random.default_rng(np.random.SeedSequence(whole(seed, "seed", 0)).spawn(2)[0])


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


def learner_settings(code: int, config: TDConfig, max_steps: int) -> kernel.LearnerSettings:
    """The kernel's view of a learner: its code, one ε per episode and the hyper-parameters."""
    return kernel.LearnerSettings(
        algo=code,
        epsilons=epsilon_per_episode(config),
        softmax=config.schedule == "softmax",
        temperature=float(config.temperature),
        alpha=float(config.alpha),
        gamma=float(config.gamma),
        max_steps=max_steps,
    )


PROGRESS_CHUNKS = 100


def run_td(
    learner: Learner,
    mdp: TabularMDP,
    config: TDConfig,
    *,
    seed: int,
    backend: str = "auto",
    trace: int = 0,
    trace_from: int = 0,
    progress: Callable[[int, int], None] | None = None,
    watch: Callable[[Snapshot], None] | None = None,
) -> TrainResult:
    """Train one of the TD learners of the learner table on ``mdp`` with the kernel.

    ``trace`` updates are recorded from the first step of episode ``trace_from`` on; the
    Q-table as it stood just before them is kept as ``trace_q``, so the updates can be
    replayed from there. Episodes before ``trace_from`` run as a chunk of their own with the
    trace already full, which records nothing and changes nothing else: a run split into
    chunks is the same bytes (see below), whichever episode the trace starts at.

    ``seconds`` times the training loop only: the numba kernel is compiled (or loaded
    from numba's cache) before the clock starts. With ``progress``, the episodes run in
    about a hundred chunks and ``progress(done, total)`` is called after each; the
    kernel hands back its place in the random stream, so the result is the same bytes.
    ``watch`` is called at the same points with a :class:`Snapshot` of the run so far.
    """
    assert learner.kernel is not None, f"{learner.name} has no TD kernel"
    engine = pick_backend(backend, mdp, config)
    rng = training_rng(seed)
    check_trace(trace, trace_from, config.episodes)
    world = world_arrays(mdp)
    cap = step_cap(config.max_steps, mdp.max_steps)
    settings = learner_settings(learner.kernel, config, cap)
    run = run_arrays(
        learner.kernel,
        mdp.n_states,
        mdp.n_actions,
        config.episodes,
        q_init=config.q_init,
        trace=trace,
    )
    if engine == "python":
        world, settings, run = as_lists(world), as_lists(settings), as_lists(run)
        td_kernel: Any = kernel.td_kernel
    else:
        from rewardlab.engine import numba_td_kernel

        td_kernel = numba_td_kernel()
    episodes = config.episodes
    # Without anyone watching, one call runs everything; else about a hundred chunks.
    watched = progress is not None or watch is not None
    size = max(1, -(-episodes // PROGRESS_CHUNKS)) if watched else episodes
    recorded, at = 0, kernel.RNG_BLOCK
    n_states, n_actions = mdp.n_states, mdp.n_actions

    def estimate() -> NDArray[np.float64]:
        tables = np.array(run.q, dtype=np.float64).reshape(-1, n_states, n_actions)
        # Double Q's estimate is the mean of its two tables (the third one is their sum).
        mean: NDArray[np.float64] = (
            tables[0] if learner.kernel != kernel.DOUBLE_Q else (tables[0] + tables[1]) / 2
        )
        return mean

    # Chunk edges: every ``size`` episodes, and where the trace starts.
    edges = [*sorted({*range(0, episodes, size), trace_from} - {episodes}), episodes]
    trace_q = estimate() if trace_from == 0 else None
    started = time.perf_counter()
    watching = 0.0  # seconds spent in the callbacks, which are not training time
    for first, last in itertools.pairwise(edges):
        if first == trace_from:
            trace_q = estimate()
        # Before the trace's first episode the trace counts as full, so nothing is recorded.
        already = recorded if first >= trace_from else len(run.trace_ints) // kernel.TRACE_INTS
        done, at = td_kernel(world, settings, run, rng, at, first, last, already)
        if first >= trace_from:
            recorded = done
        if last % size == 0 or last == episodes:
            called = time.perf_counter()
            if progress is not None:
                progress(last, episodes)
            if watch is not None:
                watch(
                    Snapshot(
                        last,
                        episodes,
                        estimate(),
                        np.asarray(run.returns[:last], dtype=np.float64),
                        np.asarray(run.successes[:last], dtype=np.bool_),
                    )
                )
            watching += time.perf_counter() - called
    seconds = time.perf_counter() - started - watching
    q = estimate()
    return TrainResult(
        algo=learner.name,
        config=config,
        seed=int(seed),
        backend=engine,
        seconds=seconds,
        q=q,
        returns=np.asarray(run.returns, dtype=np.float64),
        lengths=np.asarray(run.lengths, dtype=np.int64),
        epsilons=np.asarray(settings.epsilons, dtype=np.float64),
        successes=np.asarray(run.successes, dtype=np.bool_),
        explored=np.asarray(run.explored, dtype=np.int64),
        mdp=mdp,
        env_name=mdp.name,
        trace=_trace_records(mdp, run, int(recorded), config),
        trace_q=trace_q,
    )


def _trace_records(
    mdp: TabularMDP, run: kernel.RunArrays, recorded: int, config: TDConfig
) -> list[dict[str, Any]]:
    ints = np.asarray(run.trace_ints, dtype=np.int64).reshape(-1, kernel.TRACE_INTS)
    floats = np.asarray(run.trace_floats, dtype=np.float64).reshape(-1, kernel.TRACE_FLOATS)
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
