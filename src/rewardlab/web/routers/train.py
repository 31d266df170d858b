"""Training on the server (8.6–8.8, 8.13, the mini project)."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from rewardlab.errors import ConfigError
from rewardlab.jsonable import jsonable
from rewardlab.limits import FULL_RUN_MAX_STEPS, LONG_EPISODES_MAX_RUN, MAX_ENV_STEPS
from rewardlab.web import worlds
from rewardlab.web.errors import refusals
from rewardlab.web.schemas import TrainIn, TrainOut

router = APIRouter(prefix="/api", tags=["train"])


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


@router.post("/train", response_model=TrainOut, responses=refusals(400, 422))
def train(spec: TrainIn) -> dict[str, Any]:
    """Train a tabular learner; the answer is the run's one JSON form (``train --json``)."""
    import rewardlab

    world = worlds.world_from(spec)
    _check_budget(spec.episodes, world.max_steps)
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
