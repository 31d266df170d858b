"""Saved grid designs (Activities 1–2)."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, HTTPException, Path

from rewardlab.store import Design
from rewardlab.web import worlds
from rewardlab.web.deps import StoreDep
from rewardlab.web.errors import refusals
from rewardlab.web.schemas import DesignIn, DesignListOut, DesignOut

router = APIRouter(prefix="/api/designs", tags=["designs"])

DesignId = Annotated[int, Path(ge=1, le=2**31 - 1, description="A saved design's id.")]
"""Ids the store's integer column holds on every database (PostgreSQL's is 32-bit)."""


@router.get("", response_model=DesignListOut)
def list_designs(store: StoreDep) -> dict[str, Any]:
    """Every saved design, by name."""
    return {"designs": store.designs()}


@router.post("", response_model=DesignOut, responses=refusals(400, 422))
def save_design(design: DesignIn, store: StoreDep) -> Design:
    """Save a design after checking it is a valid map (same name: replaced)."""
    world = worlds.designed(design.text, design.rewards)
    return store.save_design(design.name.strip(), world.layout.to_text(), world.rewards.as_dict())


@router.get("/{design_id}", response_model=DesignOut, responses=refusals(404, 422))
def get_design(design_id: DesignId, store: StoreDep) -> Design:
    """One saved design."""
    found = store.design(design_id)
    if found is None:
        raise HTTPException(404, detail=f"no saved design has id {design_id}")
    return found
