"""Saved grid designs (Activities 1–2)."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, HTTPException, Path

from rewardlab.envs import GridWorld
from rewardlab.limits import MAX_RECORD_ID
from rewardlab.store import Design
from rewardlab.web import worlds
from rewardlab.web.deps import PageDep, StoreDep
from rewardlab.web.errors import refusals
from rewardlab.web.schemas import DesignIn, DesignListOut, DesignOut

router = APIRouter(prefix="/api/designs", tags=["designs"])

DesignId = Annotated[int, Path(ge=1, le=MAX_RECORD_ID, description="A saved design's id.")]


def _rules(world: GridWorld) -> dict[str, Any]:
    return {"danger": world.danger.value, "slip": float(world.slip), "max_steps": world.max_steps}


_DEFAULT_RULES = _rules(GridWorld.from_text("S G"))
"""What a rule the store does not hold means: a grid world's own default."""


def _out(design: Design) -> dict[str, Any]:
    return {
        "id": design.id,
        "name": design.name,
        "text": design.text,
        "rewards": design.rewards,
        **_DEFAULT_RULES,
        **design.rules,
        "created_at": design.created_at,
    }


@router.get("", response_model=DesignListOut, responses=refusals(422))
def list_designs(store: StoreDep, page: PageDep) -> dict[str, Any]:
    """Saved designs by name, one page at a time (``limit``, ``offset``; ``next_offset``)."""
    total = store.count_designs()
    found = store.designs(page.limit, page.offset)
    return {"designs": [_out(design) for design in found], **page.around(len(found), total)}


@router.post("", response_model=DesignOut, responses=refusals(400, 422))
def save_design(design: DesignIn, store: StoreDep) -> dict[str, Any]:
    """Save a design after checking it is a valid map with valid rules (same name: replaced)."""
    world = worlds.designed(design)
    saved = store.save_design(
        design.name.strip(), world.layout.to_text(), world.rewards.as_dict(), _rules(world)
    )
    return _out(saved)


@router.get("/{design_id}", response_model=DesignOut, responses=refusals(404, 422))
def get_design(design_id: DesignId, store: StoreDep) -> dict[str, Any]:
    """One saved design."""
    found = store.design(design_id)
    if found is None:
        raise HTTPException(404, detail=f"no saved design has id {design_id}")
    return _out(found)
