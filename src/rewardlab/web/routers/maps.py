"""Maps: list them, send one's tables, compile a design, solve exactly."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, HTTPException

from rewardlab.envs.maps import map_names
from rewardlab.planning import greedy_rollout, value_iteration
from rewardlab.web import worlds
from rewardlab.web.schemas import CompileIn, MapListOut, MapOut, SolveIn, SolveOut

router = APIRouter(prefix="/api", tags=["maps"])


@router.get("/maps", response_model=MapListOut)
def list_maps() -> dict[str, Any]:
    """Every built-in map's name, size and one-line summary."""
    return worlds.listing()


@router.post("/maps/compile", response_model=MapOut)
def compile_map(spec: CompileIn) -> dict[str, Any]:
    """Check designed map text and turn it into the same tables as a built-in map."""
    return worlds.tables(worlds.compiled(spec))


@router.get("/maps/{name}", response_model=MapOut, responses={404: {"description": "No such map"}})
def get_map(name: str) -> dict[str, Any]:
    """A built-in map's layout, reward table and MDP tables."""
    if name not in map_names():
        raise HTTPException(
            404, detail=f"no built-in map named {name!r}; choose one of {', '.join(map_names())}"
        )
    return worlds.tables(worlds.builtin(name))


@router.post("/solve", response_model=SolveOut)
def solve(spec: SolveIn) -> dict[str, Any]:
    """Value iteration: exact values, Q-values, the optimal policy and its path."""
    world = worlds.world_from(spec)
    plan = value_iteration(world, gamma=spec.gamma)
    return {**plan.to_dict(), "path": greedy_rollout(plan.mdp, plan.q).to_dict()}
