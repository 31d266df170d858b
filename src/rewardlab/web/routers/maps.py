"""Maps: list them, send one's tables, compile a design, solve exactly."""

from __future__ import annotations

from functools import cache
from typing import Any

from fastapi import APIRouter, HTTPException, Request
from starlette.convertors import StringConvertor, register_url_convertor

from rewardlab.envs.maps import map_names
from rewardlab.envs.tables import tables
from rewardlab.errors import ConvergenceError
from rewardlab.planning import value_iteration
from rewardlab.web import worlds
from rewardlab.web.deps import PoolDep
from rewardlab.web.errors import refusals
from rewardlab.web.pool import Job, client_key
from rewardlab.web.schemas import CompileIn, MapListOut, MapOut, SolveIn, SolveOut

router = APIRouter(prefix="/api", tags=["maps"])


class _MapName(StringConvertor):
    """A path segment naming a map: any but ``compile``, which is a resource of its own.

    Without this, ``GET /api/maps/compile`` would look up a map called "compile" (404) and
    the 405 for other methods there would advertise GET as well as POST.
    """

    regex = r"(?!compile$)[^/]+"


register_url_convertor("map_name", _MapName())


@router.get("/maps", response_model=MapListOut)
def list_maps() -> dict[str, Any]:
    """Every built-in map's name, size and one-line summary."""
    return worlds.listing()


@router.post("/maps/compile", response_model=MapOut, responses=refusals(400, 422))
def compile_map(spec: CompileIn) -> dict[str, Any]:
    """Check designed map text and turn it into the same tables as a built-in map."""
    return tables(worlds.compiled(spec))


@router.get("/maps/{name:map_name}", response_model=MapOut, responses=refusals(404))
def get_map(name: str) -> dict[str, Any]:
    """A built-in map's layout, reward table and MDP tables."""
    if name not in map_names():
        raise HTTPException(
            404, detail=f"no built-in map named {name!r}; choose one of {', '.join(map_names())}"
        )
    return _builtin_tables(name)


@cache
def _builtin_tables(name: str) -> dict[str, Any]:
    # A built-in map never changes: a class opening the chapter map builds its tables once.
    return tables(worlds.builtin(name))


@router.post("/solve", response_model=SolveOut, responses=refusals(400, 422, 429, 503))
async def solve(spec: SolveIn, request: Request, pool: PoolDep) -> dict[str, Any]:
    """Value iteration: exact values, Q-values, the optimal policy and its walk.

    It runs in the training pool, with training's queue limit, deadline and rate limit.
    Refused (422, field ``gamma``) when the values never settle: with γ at or near 1 on a
    world where wandering costs nothing, which no schema can tell from the request.
    """

    def work(job: Job) -> dict[str, Any]:
        try:
            plan = value_iteration(worlds.world_from(spec), gamma=spec.gamma)
        except ConvergenceError as error:
            raise ConvergenceError(str(error), field="gamma") from None
        solved: dict[str, Any] = plan.to_dict()
        job.check()
        return solved

    return await pool.run(client_key(request), work, request)
