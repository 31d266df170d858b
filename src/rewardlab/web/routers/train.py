"""Training on the server (8.6–8.8, 8.13, the mini project), in the training pool."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Request

from rewardlab.agents.learners import learner
from rewardlab.engine import numba_available
from rewardlab.errors import ConfigError
from rewardlab.jsonable import jsonable
from rewardlab.limits import MAX_ENV_STEPS
from rewardlab.web import worlds
from rewardlab.web.deps import PoolDep
from rewardlab.web.errors import refusals
from rewardlab.web.pool import Job, client_key
from rewardlab.web.schemas import TrainIn, TrainOut

router = APIRouter(prefix="/api", tags=["train"])


@router.post("/train", response_model=TrainOut, responses=refusals(400, 422, 429, 503))
async def train(spec: TrainIn, request: Request, pool: PoolDep) -> dict[str, Any]:
    """Train a tabular learner; the answer is the run's one JSON form (``train --json``).

    The run waits its turn in the training pool: 503 with ``Retry-After`` when the queue is
    full or the run passes its deadline, 429 when one student starts too many.
    """
    return await pool.run(client_key(request), lambda job: run_training(spec, job), request)


def run_training(spec: TrainIn, job: Job | None = None) -> dict[str, Any]:
    """Build the world, train (stopping early if ``job`` says so) and package the run."""
    import rewardlab

    world = worlds.world_from(spec)
    budget = spec.episodes * world.max_steps
    if budget > MAX_ENV_STEPS:
        raise ConfigError(
            f"episodes × max_steps = {spec.episodes} × {world.max_steps} = {budget:,} "
            f"environment steps, more than the {MAX_ENV_STEPS:,} one request may run; "
            f"lower episodes to {MAX_ENV_STEPS // world.max_steps} or lower max_steps",
            field="episodes",
        )
    # The compiled kernel: the same numbers as CPython's, in milliseconds, without the GIL.
    compiled = numba_available() and learner(spec.algo).kernel is not None
    result = rewardlab.train(
        world,
        algo=spec.algo,
        episodes=spec.episodes,
        seed=spec.seed,
        alpha=spec.alpha,
        gamma=spec.gamma,
        epsilon=spec.epsilon,
        schedule=spec.schedule,
        epsilon_min=spec.epsilon_min,
        temperature=spec.temperature,
        trace=spec.trace,
        backend="numba" if compiled else "auto",
        progress=None if job is None else job.check,
    )
    if job is not None:
        job.check()
    payload: dict[str, Any] = jsonable(result.to_dict())
    return payload
