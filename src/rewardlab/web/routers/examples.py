"""The chapter's Python examples (8.10–8.13) with the output they really print."""

from __future__ import annotations

from functools import cache
from typing import Any

from fastapi import APIRouter, HTTPException

from rewardlab.lessons.examples import example_ids, run_example
from rewardlab.web.errors import refusals
from rewardlab.web.schemas import ExampleListOut, ExampleOut

router = APIRouter(prefix="/api/examples", tags=["examples"])


@cache
def _run(example_id: str) -> dict[str, Any]:
    # Runs are seeded (seed 0, as in `rewardlab examples`), so one run serves every visitor.
    return run_example(example_id).to_dict()


@router.get("", response_model=ExampleListOut)
def list_examples() -> dict[str, Any]:
    """Every example's code, its real output and what the chapter says it prints."""
    return {"examples": [_run(example_id) for example_id in example_ids()]}


@router.get("/{example_id}", response_model=ExampleOut, responses=refusals(404))
def get_example(example_id: str) -> dict[str, Any]:
    """One example, run for real."""
    if example_id not in example_ids():
        raise HTTPException(
            404, detail=f"no example {example_id!r}; the examples are {', '.join(example_ids())}"
        )
    return _run(example_id)
