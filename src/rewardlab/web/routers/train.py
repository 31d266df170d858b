"""Training on the server (8.6–8.8, 8.13, the mini project)."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from rewardlab.errors import ConfigError
from rewardlab.jsonable import jsonable
from rewardlab.limits import MAX_ENV_STEPS
from rewardlab.web import worlds
from rewardlab.web.errors import refusals
from rewardlab.web.schemas import TrainIn, TrainOut

router = APIRouter(prefix="/api", tags=["train"])


@router.post("/train", response_model=TrainOut, responses=refusals(400, 422))
def train(spec: TrainIn) -> dict[str, Any]:
    """Train a tabular learner; the answer is the run's one JSON form (``train --json``)."""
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
    )
    payload: dict[str, Any] = jsonable(result.to_dict())
    return payload
