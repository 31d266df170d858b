"""Sweeps: every algorithm × every hyper-parameter setting × every seed, in one table.

Each cell of the sweep is one :func:`rewardlab.train` run, so it gives the same numbers
wherever it runs: in local processes (the default) or as tasks on a Ray cluster
(``executor="ray"``; Ray is the optional extra ``rewardlab[ray]`` and is imported only
then). Rows come back in sweep order whatever order the workers finish in.
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import multiprocessing
import os
from collections.abc import Iterable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.agents.learners import algorithm_name
from rewardlab.batch.parallel import check_workers
from rewardlab.errors import ConfigError

EXECUTORS = ("processes", "ray")
SWEEPABLE = ("alpha", "gamma", "epsilon", "temperature", "q_init", "epsilon_min")
"""Hyper-parameters a sweep may vary (the others are fixed for the whole sweep)."""
TAIL = 0.1
"""Share of the last episodes that ``final_return`` and ``final_success`` average over."""


@dataclass(frozen=True)
class Task:
    """One cell of a sweep."""

    algo: str
    params: tuple[tuple[str, float], ...]
    seed: int


@dataclass(frozen=True, eq=False)
class SweepResult:
    """One row per run (``rows``) and each run's return curve (``curves``, same order)."""

    rows: list[dict[str, Any]]
    curves: NDArray[np.float64]
    """Shape ``(n_runs, episodes)``."""
    executor: str

    def to_csv(self) -> str:
        out = io.StringIO()
        writer = csv.DictWriter(out, fieldnames=list(self.rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(self.rows)
        return out.getvalue()

    def to_json(self) -> str:
        return json.dumps({"executor": self.executor, "rows": self.rows})

    def groups(self) -> dict[str, NDArray[np.float64]]:
        """Return curves grouped by algorithm and setting (seeds stacked), for plotting."""
        labels = [_label(row) for row in self.rows]
        return {
            label: self.curves[[i for i, x in enumerate(labels) if x == label]]
            for label in dict.fromkeys(labels)
        }

    def plot(self, *, window: int = 10) -> Any:
        """Mean return ± one standard deviation over seeds, one band per setting."""
        from rewardlab.plots import curve_band

        return curve_band(self.groups(), window=window, title="Sweep: mean over seeds ± 1 sd")


def sweep(
    env: Any = "chapter",
    *,
    algos: Sequence[str] = ("q_learning",),
    grid: Mapping[str, Sequence[float]] | None = None,
    seeds: Iterable[int] = range(3),
    executor: str = "processes",
    workers: int | None = None,
    **fixed: Any,
) -> SweepResult:
    """Run ``algos × product(grid) × seeds`` and collect one row per run.

    Args:
        env: a picklable environment for :func:`rewardlab.train` (a map name is simplest).
        algos: learner names.
        grid: hyper-parameter name → values, e.g. ``{"alpha": [0.1, 0.5]}``; names from
            :data:`SWEEPABLE`.
        seeds: seeds per setting.
        executor: ``processes`` (this machine's cores) or ``ray`` (the Ray cluster that
            ``ray.init`` connected to; a local one is started if none is).
        workers: processes for the ``processes`` executor (default: one per core).
        fixed: other arguments of :func:`rewardlab.train` kept for every run (``episodes``…).

    Returns:
        A :class:`SweepResult`; each row has ``algo``, the swept values, ``seed``,
        ``final_return``, ``final_success``, ``optimal``, ``steps``, ``seconds``, ``backend``.

    Raises:
        ConfigError: an unknown executor, algorithm or swept name, an empty sweep, a
            worker count that is not a whole number ≥ 1, or Ray missing when
            ``executor="ray"``.
    """
    if executor not in EXECUTORS:
        raise ConfigError(
            f"unknown executor {executor!r}; choose one of {', '.join(EXECUTORS)}",
            field="executor",
        )
    check_workers(workers)
    grid = dict(grid or {})
    for name, values in grid.items():
        if name not in SWEEPABLE:
            raise ConfigError(
                f"cannot sweep {name!r}; sweepable are {', '.join(SWEEPABLE)}", field="grid"
            )
        if not values:
            raise ConfigError(f"grid value list for {name!r} is empty", field="grid")
    names = [algorithm_name(a) for a in algos]
    seed_list = [int(s) for s in seeds]
    settings = [
        tuple(zip(grid, values, strict=True)) for values in itertools.product(*grid.values())
    ]
    tasks = [Task(a, p, s) for a in names for p in settings for s in seed_list]
    if not tasks:
        raise ConfigError("the sweep is empty; give at least one algorithm and seed", field="seeds")
    # One tiny run here turns a bad fixed argument into one clear error, not one per task.
    _run(env, Task(names[0], settings[0], seed_list[0]), {**fixed, "episodes": 1})
    if executor == "ray":
        outputs = _on_ray(env, tasks, fixed)
    else:
        outputs = _in_processes(env, tasks, fixed, workers)
    rows = [row for row, _ in outputs]
    return SweepResult(rows, np.stack([curve for _, curve in outputs]), executor)


def parse_grid(items: Sequence[str]) -> dict[str, list[float]]:
    """CLI ``--grid alpha=0.1,0.5 --grid gamma=0.9`` → ``{"alpha": [0.1, 0.5], ...}``.

    Raises:
        ConfigError: an item without ``=`` or with a value that is not a number.
    """
    grid: dict[str, list[float]] = {}
    for item in items:
        name, sep, values = item.partition("=")
        if not sep:
            raise ConfigError(
                f"grid item {item!r} needs NAME=V1,V2 (e.g. alpha=0.1,0.5)", field="grid"
            )
        try:
            grid[name.strip()] = [float(v) for v in values.split(",")]
        except ValueError:
            raise ConfigError(f"grid item {item!r}: values must be numbers", field="grid") from None
    return grid


def _label(row: Mapping[str, Any]) -> str:
    swept = [f"{k}={row[k]}" for k in row if k in SWEEPABLE]
    return " ".join([row["algo"], *swept])


def _run(env: Any, task: Task, fixed: Any) -> tuple[dict[str, Any], Any]:
    from rewardlab.agents.training import train

    settings: dict[str, Any] = {**fixed, **dict(task.params)}
    result = train(env, algo=task.algo, seed=task.seed, **settings)
    tail = max(1, int(len(result.returns) * TAIL))
    header = result.header()
    row = {
        "algo": header["algo"],
        **dict(task.params),
        "seed": header["seed"],
        "episodes": header["episodes"],
        "final_return": float(result.returns[-tail:].mean()),
        "final_success": float(result.successes[-tail:].mean()),
        "optimal": result.optimal,
        **{key: header[key] for key in ("steps", "seconds", "backend")},
    }
    return row, result.returns


def _in_processes(
    env: Any, tasks: list[Task], fixed: dict[str, Any], workers: int | None
) -> list[tuple[dict[str, Any], Any]]:
    count = min(workers or os.cpu_count() or 1, len(tasks))
    if count == 1:
        return [_run(env, task, fixed) for task in tasks]
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    with ProcessPoolExecutor(max_workers=count, mp_context=context) as pool:
        return list(pool.map(_run, itertools.repeat(env), tasks, itertools.repeat(fixed)))


def _on_ray(env: Any, tasks: list[Task], fixed: dict[str, Any]) -> list[tuple[dict[str, Any], Any]]:
    try:
        import ray
    except ImportError:
        raise ConfigError(
            "the ray executor needs Ray: pip install 'rewardlab[ray]'", field="executor"
        ) from None
    if not ray.is_initialized():
        ray.init(include_dashboard=False)
    remote_run = ray.remote(_run)
    env_ref, fixed_ref = ray.put(env), ray.put(fixed)
    return list(ray.get([remote_run.remote(env_ref, task, fixed_ref) for task in tasks]))


__all__ = ["EXECUTORS", "SWEEPABLE", "SweepResult", "parse_grid", "sweep"]
