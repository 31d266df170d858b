"""Training on the server (8.6–8.8, 8.13, the mini project)."""

from __future__ import annotations

from typing import Any

import numpy as np
from fastapi import APIRouter

from rewardlab.errors import ConfigError
from rewardlab.jsonable import jsonable
from rewardlab.planning.result import optimal_action_mask
from rewardlab.web import worlds
from rewardlab.web.errors import refusals
from rewardlab.web.limits import MAX_ENV_STEPS
from rewardlab.web.schemas import TrainIn, TrainOut

router = APIRouter(prefix="/api", tags=["train"])


@router.post("/train", response_model=TrainOut, responses=refusals(400, 422))
def train(spec: TrainIn) -> dict[str, Any]:
    """Train a tabular learner and return its curve, Q-table, policy, path and first updates."""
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
    mdp = world.mdp()
    v = result.q.max(axis=1)
    v[mdp.terminal_mask] = 0.0
    # Every action tied for best: the walk and the evaluation pick among these at random.
    best = optimal_action_mask(result.q)
    best_actions = [
        [] if mdp.terminal_mask[state] else np.flatnonzero(best[state]).tolist()
        for state in range(mdp.n_states)
    ]
    evaluation = result.evaluate(episodes=100, seed=spec.seed)
    rollout = result.path
    assert rollout is not None, "every web world has a model, so training gives a path"
    payload: dict[str, Any] = jsonable(
        {
            "algo": result.algo,
            "seed": result.seed,
            "backend": result.backend,
            "seconds": result.seconds,
            "episodes": spec.episodes,
            "q": result.q.tolist(),
            "v": v.tolist(),
            "policy": result.policy,
            "best_actions": best_actions,
            "returns": result.returns.tolist(),
            "lengths": result.lengths.tolist(),
            "epsilons": result.epsilons.tolist(),
            "successes": result.successes.tolist(),
            "explored": result.explored.tolist(),
            "path": rollout.to_dict(),
            "evaluation": {
                "success_rate": evaluation.success_rate,
                "mean_return": evaluation.mean_return,
                "mean_length": evaluation.mean_length,
            },
            "optimal": result.optimal,
            "trace": list(result.trace),
        }
    )
    return payload
