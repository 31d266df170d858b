"""Many seeds at once: the same training run for N seeds, spread over the machine's cores.

Each seed is an ordinary :func:`rewardlab.train` run, so seed 7 here gives the same bytes
as ``train(..., seed=7)`` alone, whatever the number of workers. Workers are processes
(CPython and numba both keep one core busy per process); on Linux they are forked after
the numba kernel is loaded, so no worker compiles or loads it again.
"""

from __future__ import annotations

import mmap
import multiprocessing
import os
import re
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.agents.exploration import epsilon_per_episode
from rewardlab.agents.result import TrainResult
from rewardlab.agents.runner import pick_backend
from rewardlab.checks import whole
from rewardlab.engine import numba_td_kernel
from rewardlab.envs.mdp import ENDINGS, Ending
from rewardlab.errors import ConfigError

MAX_SEEDS = 100_000


def parse_seed_range(text: str) -> list[int]:
    """Seeds from CLI text: ``"0-99"``, ``"3"``, or a comma list of both (``"0-4,10,20-22"``).

    Raises:
        ConfigError: text that is not whole numbers and ranges, a range that runs
            backwards, a seed repeated, or more than 100,000 seeds.
    """
    ranges: list[range] = []
    for part in str(text).replace(" ", "").split(","):
        match = re.fullmatch(r"(\d+)(?:-(\d+))?", part)
        if match is None:
            raise ConfigError(
                f"seeds must look like 0-99, 7 or 0-4,10; got {text!r}", field="seeds"
            )
        first = int(match.group(1))
        last = int(match.group(2)) if match.group(2) is not None else first
        if last < first:
            raise ConfigError(
                f"seed range {part!r} runs backwards; write it as {last}-{first}", field="seeds"
            )
        ranges.append(range(first, last + 1))
    # Counted before any list is built, so 0-999999999 fails at once instead of filling memory.
    count = sum(len(r) for r in ranges)
    if count > MAX_SEEDS:
        raise ConfigError(
            f"at most {MAX_SEEDS} seeds at once, got {count} ({text!r}); "
            "split them over several runs",
            field="seeds",
        )
    seeds = [seed for r in ranges for seed in r]
    if len(set(seeds)) != len(seeds):
        raise ConfigError(f"seeds {text!r} name some seed twice", field="seeds")
    return seeds


def check_workers(workers: Any) -> int | None:
    """``workers`` checked: a whole number ≥ 1, or ``None`` for one process per core.

    Raises:
        ConfigError: anything else, 0 and negative numbers included.
    """
    if workers is None:
        return None
    return whole(workers, "workers", 1, fix="; leave it out to use one process per core")


@dataclass(frozen=True, eq=False)
class ManyResult:
    """One run per seed, in seed order, and what they add up to."""

    results: tuple[TrainResult, ...]
    seconds: float
    """Wall-clock time of the whole batch."""
    workers: int
    """Processes the seeds were spread over."""

    @property
    def seeds(self) -> list[int]:
        return [r.seed for r in self.results]

    @cached_property
    def returns(self) -> NDArray[np.float64]:
        """Return of every episode of every seed, shape ``(n_seeds, episodes)``."""
        return np.stack([r.returns for r in self.results])

    @property
    def mean_returns(self) -> NDArray[np.float64]:
        """Mean return over seeds, per episode."""
        mean: NDArray[np.float64] = self.returns.mean(axis=0)
        return mean

    @property
    def std_returns(self) -> NDArray[np.float64]:
        """Spread (standard deviation over seeds) of the return, per episode."""
        spread: NDArray[np.float64] = self.returns.std(axis=0)
        return spread

    @property
    def steps(self) -> int:
        return sum(r.steps for r in self.results)

    def summary(self) -> dict[str, Any]:
        """The batch in JSON-ready numbers: curves' mean and spread, speed, verdicts.

        It starts with the fields its runs share from :meth:`TrainResult.header`.
        """
        first = self.results[0]
        endings = np.stack([r.endings for r in self.results])
        success = (endings == Ending.GOAL).mean(axis=0)
        optimal = [r.optimal for r in self.results]
        shared = first.header()
        return {
            **{key: shared[key] for key in ("env", "algo", "episodes", "config")},
            "seeds": self.seeds,
            "backends": sorted({r.backend for r in self.results}),
            "workers": self.workers,
            "seconds": self.seconds,
            "steps": self.steps,
            "steps_per_second": self.steps / self.seconds if self.seconds > 0 else None,
            "mean_returns": self.mean_returns.tolist(),
            "std_returns": self.std_returns.tolist(),
            "success_rate_per_episode": success.tolist(),
            "ending_rates_per_episode": {
                ending.label: (endings == ending).mean(axis=0).tolist() for ending in ENDINGS
            },
            "final_mean_return": float(self.mean_returns[-1]),
            "optimal_share": None
            if None in optimal
            else sum(bool(o) for o in optimal) / len(optimal),
        }

    def plot(self, *, window: int = 1) -> Any:
        """The mean return ± one standard deviation over seeds (a matplotlib Figure)."""
        from rewardlab.plots import curve_band

        first = self.results[0]
        title = f"{first.algo.replace('_', '-')} on {first.env_name}: mean return over seeds"
        return curve_band({first.algo.replace("_", "-"): self.returns}, window=window, title=title)


def train_many(
    env: Any = "chapter",
    *,
    seeds: Iterable[int] | str = range(10),
    workers: int | None = None,
    **train_kwargs: Any,
) -> ManyResult:
    """Train the same learner once per seed, in parallel, with :func:`rewardlab.train`.

    Args:
        env: anything :func:`rewardlab.train` accepts that can be pickled (map names,
            rewardlab worlds, TabularMDPs and Gymnasium toy-text envs can).
        seeds: the seeds, or CLI text such as ``"0-99"`` (see :func:`parse_seed_range`).
        workers: processes to use; default one per core, never more than there are seeds.
        train_kwargs: the other arguments of :func:`rewardlab.train` (``algo``,
            ``episodes``, ``alpha``, ``backend``, …).

    Returns:
        A :class:`ManyResult` with the runs in the order of ``seeds``.

    Raises:
        ConfigError: no seeds, a bad seed list or worker count, or a bad hyper-parameter
            (checked once, before any worker starts).
    """
    from rewardlab.agents.training import train

    seed_list = parse_seed_range(seeds) if isinstance(seeds, str) else [int(s) for s in seeds]
    if not seed_list:
        raise ConfigError("seeds is empty; give at least one seed, e.g. 0-9", field="seeds")
    count = min(check_workers(workers) or os.cpu_count() or 1, len(seed_list))
    started = time.perf_counter()
    # A one-episode run here checks every argument before any worker starts.
    probe = train(env, seed=seed_list[0], **{**train_kwargs, "episodes": 1})
    # Runs get the model, not the env: converting a Gymnasium P table once per seed
    # would cost more than training on it.
    model = env if probe.mdp is None else probe.mdp
    if count == 1:
        runs = [train(model, seed=s, **train_kwargs) for s in seed_list]
    else:
        if probe.mdp is not None:
            config = replace(probe.config, episodes=train_kwargs.get("episodes", 500))
            if pick_backend(train_kwargs.get("backend", "auto"), probe.mdp, config) == "numba":
                # Loaded before the workers fork, so none of them loads it again.
                numba_td_kernel()
        runs = _in_processes(model, seed_list, count, train_kwargs)
    results = tuple(replace(r, mdp=probe.mdp, world=probe.world) for r in runs)
    return ManyResult(results, time.perf_counter() - started, count)


CURVES = {"returns": np.float64, "lengths": np.int64, "endings": np.int8, "explored": np.int64}
"""The per-episode arrays a worker writes straight into memory shared with the parent."""
_NO_EPISODES = np.zeros(0)


def _in_processes(
    env: Any, seeds: Sequence[int], workers: int, train_kwargs: dict[str, Any]
) -> list[TrainResult]:
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    # A few chunks per worker keep both cores busy when seeds take unequal time.
    n_chunks = min(len(seeds), workers * 16)
    chunks = [list(seeds[i::n_chunks]) for i in range(n_chunks)]
    # Forked workers inherit shared pages: they write each run's curves there instead of
    # pickling them back, which cost the parent more time than the training saved.
    forked = context.get_start_method() == "fork"
    episodes = int(train_kwargs.get("episodes", 500))
    curves = _shared_curves(len(seeds), episodes) if forked else None
    rows = {seed: row for row, seed in enumerate(seeds)}
    _set_job(env, train_kwargs, curves, rows)
    try:
        with ProcessPoolExecutor(
            max_workers=workers,
            mp_context=context,
            initializer=_set_job,
            # A forked worker gets these objects themselves (the shared pages included);
            # a spawned one gets pickled copies, so it sends its curves back instead.
            initargs=(env, train_kwargs, curves, rows),
        ) as pool:
            runs = [r for chunk in pool.map(_train_chunk, chunks) for r in chunk]
    finally:
        _job.clear()
    by_seed = {r.seed: r for r in runs}
    if curves is None:
        return [by_seed[s] for s in seeds]
    # The results keep views of the shared pages (which live as long as the arrays do):
    # copying 10⁸ bytes out of fresh pages would cost as long as a core's share of training.
    epsilons = epsilon_per_episode(runs[0].config)
    finished = []
    for s in seeds:
        own: dict[str, Any] = {name: curves[name][rows[s]] for name in CURVES}
        finished.append(replace(by_seed[s], epsilons=epsilons, **own))
    return finished


def _shared_curves(n_seeds: int, episodes: int) -> dict[str, NDArray[Any]]:
    """One ``(n_seeds, episodes)`` array per curve, in anonymous memory shared on fork."""
    arrays: dict[str, NDArray[Any]] = {}
    for name, dtype in CURVES.items():
        pages = mmap.mmap(-1, max(1, n_seeds * episodes * np.dtype(dtype).itemsize))
        arrays[name] = np.frombuffer(pages, dtype=dtype, count=n_seeds * episodes).reshape(
            n_seeds, episodes
        )
    return arrays


_job: dict[str, Any] = {}


def _set_job(
    env: Any,
    train_kwargs: dict[str, Any],
    curves: dict[str, NDArray[Any]] | None,
    rows: dict[int, int],
) -> None:
    _job.update(env=env, kwargs=train_kwargs, curves=curves, rows=rows)


def _train_chunk(seeds: list[int]) -> list[TrainResult]:
    from rewardlab.agents.training import train

    results = []
    curves = _job["curves"]
    for seed in seeds:
        result = train(_job["env"], seed=seed, **_job["kwargs"])
        if curves is not None:
            row = _job["rows"][seed]
            for name in CURVES:
                curves[name][row] = getattr(result, name)
            empty: dict[str, Any] = {name: _NO_EPISODES for name in CURVES}
            result = replace(result, epsilons=_NO_EPISODES, **empty)
        # The model goes back to the parent once, not once per seed.
        results.append(replace(result, mdp=None, world=None))
    return results
