"""Training on the server (8.6–8.8, 8.13, the mini project), in the training pool.

Every run waits its turn in the pool: 503 with ``Retry-After`` when the queue is full or
the run passes its deadline, 429 when one student starts too many.
"""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Request

from rewardlab.agents.learners import learner
from rewardlab.engine import numba_available
from rewardlab.errors import ConfigError
from rewardlab.jsonable import jsonable
from rewardlab.limits import FULL_RUN_MAX_STEPS, LONG_EPISODES_MAX_RUN, MAX_ENV_STEPS
from rewardlab.web import worlds
from rewardlab.web.deps import PoolDep
from rewardlab.web.errors import refusals
from rewardlab.web.pool import Job, client_key
from rewardlab.web.schemas import (
    TraceIn,
    TraceOut,
    TrainIn,
    TrainOut,
    TrainSeedsIn,
    TrainSeedsOut,
)

router = APIRouter(prefix="/api", tags=["train"])


@router.post("/train", response_model=TrainOut, responses=refusals(400, 422, 429, 503))
async def train(spec: TrainIn, request: Request, pool: PoolDep) -> dict[str, Any]:
    """Train a tabular learner; the answer is the run's one JSON form (``train --json``)."""
    return await pool.run(client_key(request), lambda job: run_training(spec, job), request)


def run_training(spec: TrainIn, job: Job | None = None) -> dict[str, Any]:
    """Build the world, train (stopping early if ``job`` says so) and package the run."""
    world = _budgeted_world(spec)
    payload: dict[str, Any] = jsonable(_run(world, spec, spec.seed, spec.trace, job).to_dict())
    return payload


@router.post("/train/trace", response_model=TraceOut, responses=refusals(400, 422, 429, 503))
async def train_trace(spec: TraceIn, request: Request, pool: PoolDep) -> dict[str, Any]:
    """The same run's single updates from episode ``trace_from`` on (the update stepper)."""
    return await pool.run(client_key(request), lambda job: _trace(spec, job), request)


def _trace(spec: TraceIn, job: Job) -> dict[str, Any]:
    world = _budgeted_world(spec)
    result = _run(world, spec, spec.seed, spec.trace, job, spec.trace_from)
    payload: dict[str, Any] = jsonable(
        {
            "trace_from": spec.trace_from,
            "trace": result.trace,
            "trace_q": None if result.trace_q is None else result.trace_q.tolist(),
        }
    )
    return payload


@router.post("/train/seeds", response_model=TrainSeedsOut, responses=refusals(400, 422, 429, 503))
async def train_seeds(spec: TrainSeedsIn, request: Request, pool: PoolDep) -> dict[str, Any]:
    """The same run for ``seeds`` seeds from ``seed`` on: every seed's curve, for a mean ± band."""
    return await pool.run(client_key(request), lambda job: _seeds(spec, job), request)


def _seeds(spec: TrainSeedsIn, job: Job) -> dict[str, Any]:
    world = _budgeted_world(spec)
    _check_seed_budget(spec.seeds, spec.episodes, world.max_steps)
    runs = []
    seconds = 0.0
    for seed in range(spec.seed, spec.seed + spec.seeds):
        result = _run(world, spec, seed, 0, job)
        seconds += result.seconds
        summary = result.to_dict()
        runs.append(
            {
                "seed": seed,
                "returns": summary["returns"],
                "success_rate": summary["evaluation"]["success_rate"],
                "endings": summary["evaluation"]["endings"],
                "path_return": summary["rollout"]["total_reward"],
                "path_ending": summary["rollout"]["ending"],
                "greedy": summary["greedy"],
            }
        )
    payload: dict[str, Any] = jsonable(
        {"algo": spec.algo, "episodes": spec.episodes, "runs": runs, "seconds": seconds}
    )
    return payload


def _budgeted_world(spec: TrainIn) -> Any:
    """The world a training request asks for, once its run is within one request's budget."""
    world = worlds.world_from(spec)
    _check_budget(spec.episodes, world.max_steps)
    return world


def _check_budget(episodes: int, max_steps: int) -> None:
    """Refuse a run that could take more than MAX_ENV_STEPS environment steps.

    The rule is two limits rather than their product, so that the request's JSON Schema
    can state it (``TrainIn``) and a client can tell a run it may ask for.
    """
    if episodes > LONG_EPISODES_MAX_RUN and max_steps > FULL_RUN_MAX_STEPS:
        raise ConfigError(
            f"{episodes} episodes with a time limit of {max_steps} moves could run "
            f"{episodes * max_steps:,} environment steps; more than {LONG_EPISODES_MAX_RUN} "
            f"episodes need a time limit of at most {FULL_RUN_MAX_STEPS} moves, so that no "
            f"request runs more than {MAX_ENV_STEPS:,}: lower episodes to "
            f"{LONG_EPISODES_MAX_RUN} or max_steps to {FULL_RUN_MAX_STEPS}",
            field="episodes",
        )


def _check_seed_budget(seeds: int, episodes: int, max_steps: int) -> None:
    """Refuse several seeds that together could run more than ``MAX_ENV_STEPS`` steps."""
    budget = seeds * episodes * max_steps
    if budget > MAX_ENV_STEPS:
        raise ConfigError(
            f"seeds × episodes × max_steps = {seeds} × {episodes} × {max_steps} = {budget:,} "
            f"environment steps, more than the {MAX_ENV_STEPS:,} one request may run; "
            f"lower episodes to {MAX_ENV_STEPS // (seeds * max_steps)}, use fewer seeds or "
            "lower max_steps",
            field="episodes",
        )


def _run(
    world: Any, spec: TrainIn, seed: int, trace: int, job: Job | None, trace_from: int = 0
) -> Any:
    """One training run; ``job`` (the pool's) stops it between chunks when it is cancelled."""
    import rewardlab

    # The compiled kernel: the same numbers as CPython's, in milliseconds, without the GIL.
    compiled = numba_available() and learner(spec.algo).kernel is not None
    result = rewardlab.train(
        world,
        algo=spec.algo,
        episodes=spec.episodes,
        seed=seed,
        alpha=spec.alpha,
        gamma=spec.gamma,
        epsilon=spec.epsilon,
        schedule=spec.schedule,
        epsilon_min=spec.epsilon_min,
        temperature=spec.temperature,
        trace=trace,
        trace_from=trace_from,
        backend="numba" if compiled else "auto",
        progress=None if job is None else job.check,
    )
    if job is not None:
        job.check()
    return result
