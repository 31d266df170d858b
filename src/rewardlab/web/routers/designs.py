"""Saved grid designs (Activities 1–2)."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, HTTPException

from rewardlab.store import Design
from rewardlab.web import worlds
from rewardlab.web.deps import StoreDep
from rewardlab.web.schemas import DesignIn, DesignListOut, DesignOut

router = APIRouter(prefix="/api/designs", tags=["designs"])


@router.get("", response_model=DesignListOut)
def list_designs(store: StoreDep) -> dict[str, Any]:
    """Every saved design, by name."""
    return {"designs": store.designs()}


@router.post("", response_model=DesignOut)
def save_design(design: DesignIn, store: StoreDep) -> Design:
    """Save a design after checking it is a valid map (same name: replaced)."""
    world = worlds.designed(design.text, design.rewards)
    return store.save_design(design.name.strip(), world.layout.to_text(), world.rewards.as_dict())


@router.get(
    "/{design_id}", response_model=DesignOut, responses={404: {"description": "No such design"}}
)
def get_design(design_id: int, store: StoreDep) -> Design:
    """One saved design."""
    found = store.design(design_id)
    if found is None:
        raise HTTPException(404, detail=f"no saved design has id {design_id}")
    return found
