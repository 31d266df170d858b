"""Run the TD kernel on a TabularMDP: prepare its inputs, pick the engine, package the result."""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from rewardlab.agents.config import TDConfig
from rewardlab.agents.curves import late_count
from rewardlab.agents.exploration import epsilon_per_episode
from rewardlab.agents.learners import Learner
from rewardlab.agents.result import GreedyCurve, TrainResult
from rewardlab.checks import whole
from rewardlab.engine import kernel
from rewardlab.engine.arrays import as_lists, run_arrays, world_arrays
from rewardlab.envs.mdp import ENDINGS, Ending, Event, TabularMDP
from rewardlab.errors import ConfigError
from rewardlab.limits import GREEDY_CURVE_BUDGET, GREEDY_CURVE_POINTS, step_cap
from rewardlab.planning.horizon import greedy_outcomes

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


def greedy_points(mdp: TabularMDP, episodes: int, cap: int) -> list[int]:
    """The episodes after which a run measures its greedy policy (0: before any training).

    About :data:`~rewardlab.limits.GREEDY_CURVE_POINTS` of them, fewer when the model is so
    large that measuring would cost more than :data:`~rewardlab.limits.GREEDY_CURVE_BUDGET`,
    and none when not even two fit.
    """
    work = max(1, mdp.n_states * mdp.n_actions * mdp.n_outcomes * cap)
    points = min(GREEDY_CURVE_POINTS, GREEDY_CURVE_BUDGET // work)
    if points < 2:
        return []
    every = max(1, -(-episodes // points))
    return sorted({*range(0, episodes, every), episodes})


class Checkpoints:
    """Copies of a run's Q-table where its greedy curve and its settling are measured.

    ``take(done, q)`` is called as training passes each episode count; it keeps the table
    at every greedy point and at the start of the last tenth (:func:`late_count`).
    """

    def __init__(self, mdp: TabularMDP, episodes: int, cap: int) -> None:
        self.mdp, self.cap = mdp, cap
        self.points = greedy_points(mdp, episodes, cap)
        self.late_from = episodes - late_count(episodes)
        self.tables: list[NDArray[np.float64]] = []
        self.late_q: NDArray[np.float64] | None = None

    @property
    def edges(self) -> set[int]:
        """Where a chunked run must stop so that ``take`` sees these tables."""
        return {*self.points, self.late_from} if self.points else set()

    def wants(self, done: int) -> bool:
        return bool(self.points) and (done in self.points or done == self.late_from)

    def take(self, done: int, q: NDArray[np.float64]) -> None:
        if not self.points:
            return
        if done in self.points:
            self.tables.append(np.array(q, dtype=np.float64))
        if done == self.late_from:
            self.late_q = np.array(q, dtype=np.float64)

    def curve(self) -> GreedyCurve | None:
        """The greedy curve (measured exactly, after training)."""
        if not self.points:
            return None
        outcomes = greedy_outcomes(self.mdp, self.tables, self.cap)
        return GreedyCurve(
            episodes=np.asarray(self.points, dtype=np.int64),
            returns=np.asarray([o.expected_return for o in outcomes]),
            chances={
                ending.label: np.asarray([o.chances[ending.label] for o in outcomes])
                for ending in ENDINGS
            },
        )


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
    from numba's cache) before the clock starts, and the greedy curve is measured after it
    stops. The run stops at the greedy curve's points (:class:`Checkpoints`) to copy the
    Q-table; with ``progress``, also at about a hundred chunk edges, calling
    ``progress(done, total)`` after each. The kernel hands back its place in the random
    stream, so the result is the same bytes however it is split. ``watch`` is called at
    the progress edges with a :class:`Snapshot` of the run so far.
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
    # Without anyone watching, one call per checkpoint; else about a hundred chunks too.
    watched = progress is not None or watch is not None
    size = max(1, -(-episodes // PROGRESS_CHUNKS)) if watched else episodes
    recorded, at = 0, kernel.RNG_BLOCK
    n_states, n_actions = mdp.n_states, mdp.n_actions
    checkpoints = Checkpoints(mdp, episodes, cap)

    def estimate() -> NDArray[np.float64]:
        tables = np.array(run.q, dtype=np.float64).reshape(-1, n_states, n_actions)
        # Double Q's estimate is the mean of its two tables (the third one is their sum).
        mean: NDArray[np.float64] = (
            tables[0] if learner.kernel != kernel.DOUBLE_Q else (tables[0] + tables[1]) / 2
        )
        return mean

    # Chunk edges: every ``size`` episodes, where the trace starts, and the checkpoints.
    cuts = {*range(0, episodes, size), trace_from, *checkpoints.edges} - {episodes}
    edges = [*sorted(cut for cut in cuts if cut < episodes), episodes]
    trace_q = trace_tables = None
    started = time.perf_counter()
    aside = 0.0  # seconds spent in callbacks and copies, which are not training time
    for first, last in itertools.pairwise(edges):
        paused = time.perf_counter()
        if first == trace_from:
            trace_q, trace_tables = estimate(), np.array(run.q, dtype=np.float64)
        if checkpoints.wants(first):
            checkpoints.take(first, estimate())
        aside += time.perf_counter() - paused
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
                        np.asarray(run.endings[:last], dtype=np.int8) == Ending.GOAL,
                    )
                )
            aside += time.perf_counter() - called
    seconds = time.perf_counter() - started - aside
    q = estimate()
    checkpoints.take(episodes, q)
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
        endings=np.asarray(run.endings, dtype=np.int8),
        explored=np.asarray(run.explored, dtype=np.int64),
        mdp=mdp,
        env_name=mdp.name,
        trace=trace_records(
            mdp, learner, config, _trace_rows(run, int(recorded)), trace_tables,
            np.asarray(settings.epsilons, dtype=np.float64),
        ),
        trace_q=trace_q,
        greedy=checkpoints.curve(),
        late_q=checkpoints.late_q,
    )


def _trace_rows(run: kernel.RunArrays, recorded: int) -> list[tuple[list[int], list[float]]]:
    ints = np.asarray(run.trace_ints, dtype=np.int64).reshape(-1, kernel.TRACE_INTS)
    floats = np.asarray(run.trace_floats, dtype=np.float64).reshape(-1, kernel.TRACE_FLOATS)
    return [(ints[row].tolist(), floats[row].tolist()) for row in range(recorded)]


def trace_records(
    mdp: TabularMDP,
    learner: Learner,
    config: TDConfig,
    rows: list[tuple[list[int], list[float]]],
    tables: NDArray[np.float64] | None,
    epsilons: NDArray[np.float64],
) -> list[dict[str, Any]]:
    """The recorded updates as records with their arithmetic and their words.

    The run's tables as they stood before the first recorded update (``tables``, flat, all
    of Double Q's three) are replayed update by update, so each record also says which moves
    were tied for best when the robot chose (exact equality, as the kernel breaks ties) and,
    for Expected SARSA, the best and mean next Q-values its average was made of.
    """
    from rewardlab.agents.explain import CHOICES, explain

    n_actions = mdp.n_actions
    n_pairs = mdp.n_states * n_actions
    replay = None if tables is None else np.array(tables, dtype=np.float64)
    double = learner.kernel == kernel.DOUBLE_Q
    behaviour = 2 * n_pairs if double else 0
    softmax = config.schedule == "softmax"
    # Monte Carlo chooses every move of an episode on the table as it stood at the start of
    # the episode, and updates only at its end: its updates wait for the next episode.
    waits = learner.kernel is None
    pending: list[tuple[int, float]] = []
    records: list[dict[str, Any]] = []
    chosen_before: NDArray[np.float64] = np.zeros(0) if replay is None else replay
    for ints, floats in rows:
        if waits and replay is not None and records and ints[0] != records[-1]["episode"]:
            for index, value in pending:
                replay[index] = value
            pending.clear()
        episode, step, state, action, next_state, ended, choice, k = ints[:8]
        valued, next_choice, table = ints[8:]
        reward, old_q, future, target, new_q = floats
        record: dict[str, Any] = {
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
            "epsilon": float(epsilons[episode]),
            "choice": CHOICES[choice],
            "explored": choice != kernel.GREEDY,
            "best": [],
            "best_value": None,
            "next_action": None if valued < 0 else valued,
            "next_choice": CHOICES[next_choice] if learner.kernel == kernel.SARSA else None,
            "table": ("A", "B")[table] if double else None,
            "next_best": None,
            "next_mean": None,
            "event": Event(int(mdp.event[state, action, k])).label if mdp.event is not None else "",
            "slipped": bool(mdp.slipped[state, action, k]) if mdp.slipped is not None else False,
            "went": _direction(mdp, state, next_state),
        }
        if replay is not None:
            # SARSA chose this move inside the previous update, before that update was
            # written: the choice was made on the table as it stood then.
            chosen_on = (
                chosen_before
                if learner.kernel == kernel.SARSA and records and step > 0
                and records[-1]["episode"] == episode and not records[-1]["terminated"]
                else replay
            )
            base = behaviour + state * n_actions
            row = chosen_on[base : base + n_actions]
            top = float(row.max())
            record["best"] = [a for a in range(n_actions) if row[a] == top]
            record["best_value"] = top / 2 if double else top
            if learner.kernel == kernel.EXPECTED_SARSA and not ended and not softmax:
                following = replay[next_state * n_actions : (next_state + 1) * n_actions]
                record["next_best"] = float(following.max())
                record["next_mean"] = float(sum(following.tolist()) / n_actions)
            index = state * n_actions + action
            chosen_before = replay.copy()
            if waits:
                pending.append((index, new_q))
            else:
                replay[table * n_pairs + index] = new_q
            if double:
                replay[2 * n_pairs + index] = replay[index] + replay[n_pairs + index]
        said = explain(record, learner, mdp, softmax=softmax, temperature=config.temperature)
        record.update(said)
        records.append(record)
    return records


def _direction(mdp: TabularMDP, state: int, next_state: int) -> str:
    """The move from one cell to a neighbouring one (``right``), or ``""`` where none is."""
    if mdp.shape is None or not mdp.deltas:
        return ""
    n_cols = mdp.shape[1]
    step = (next_state // n_cols - state // n_cols, next_state % n_cols - state % n_cols)
    for name, delta in zip(mdp.action_names, mdp.deltas, strict=True):
        if delta == step:
            return name
    return ""
