"""Saved grid designs (Activities 1–2)."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, HTTPException, Path, Request

from rewardlab.envs import GridWorld
from rewardlab.limits import MAX_RECORD_ID
from rewardlab.store import LAB, Design
from rewardlab.web import worlds
from rewardlab.web.classroom import is_classroom, student_id
from rewardlab.web.deps import PageDep, StoreDep
from rewardlab.web.errors import refusals
from rewardlab.web.schemas import DesignIn, DesignListOut, DesignOut

router = APIRouter(prefix="/api/designs", tags=["designs"])

DesignId = Annotated[int, Path(ge=1, le=MAX_RECORD_ID, description="A saved design's id.")]


def _rules(world: GridWorld) -> dict[str, Any]:
    return {"danger": world.danger.value, "slip": float(world.slip), "max_steps": world.max_steps}


_DEFAULT_RULES = _rules(GridWorld.from_text("S G"))
"""What a rule the store does not hold means: a grid world's own default."""


def _viewer(request: Request) -> int | None:
    """Whose designs a request may see besides the shared ones (None: all, one learner)."""
    if not is_classroom(request):
        return None
    found = student_id(request)
    return NOBODY if found is None else found


NOBODY = -1
"""The viewer of a classroom request from someone who has not joined: shared designs only."""


def _out(design: Design, viewer: int | None = None) -> dict[str, Any]:
    return {
        "id": design.id,
        "name": design.name,
        "shared": design.shared,
        "mine": viewer is None or design.owner == viewer,
        "text": design.text,
        "rewards": design.rewards,
        **_DEFAULT_RULES,
        **design.rules,
        "created_at": design.created_at,
    }


@router.get("", response_model=DesignListOut, responses=refusals(422))
def list_designs(request: Request, store: StoreDep, page: PageDep) -> dict[str, Any]:
    """Saved designs by name, one page at a time (``limit``, ``offset``; ``next_offset``).

    In classroom mode: the student's own designs and those the teacher shared.
    """
    viewer = _viewer(request)
    total = store.count_designs(owner=viewer)
    found = store.designs(page.limit, page.offset, owner=viewer)
    designs = [_out(design, viewer) for design in found]
    return {"designs": designs, **page.around(len(found), total)}


@router.post("", response_model=DesignOut, responses=refusals(400, 401, 422))
def save_design(design: DesignIn, request: Request, store: StoreDep) -> dict[str, Any]:
    """Save a design after checking it is a valid map with valid rules (same name: replaced).

    In classroom mode it is the student's own: another student's design of the same name
    is a different design, never overwritten.
    """
    viewer = _viewer(request)
    if viewer == NOBODY:
        raise HTTPException(401, detail="join the class first to save designs of your own")
    world = worlds.designed(design)
    saved = store.save_design(
        design.name.strip(),
        world.layout.to_text(),
        world.rewards.as_dict(),
        _rules(world),
        owner=LAB if viewer is None else viewer,
    )
    return _out(saved, viewer)


@router.get("/{design_id}", response_model=DesignOut, responses=refusals(404, 422))
def get_design(design_id: DesignId, request: Request, store: StoreDep) -> dict[str, Any]:
    """One saved design."""
    viewer = _viewer(request)
    found = store.design(design_id)
    if found is None or not (viewer is None or found.shared or found.owner == viewer):
        raise HTTPException(404, detail=f"no saved design has id {design_id}")
    return _out(found, viewer)
