"""What the page would otherwise restate: limits, learners, schedules, words and marks."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from rewardlab import limits
from rewardlab.agents.config import SCHEDULES
from rewardlab.agents.learners import LEARNERS
from rewardlab.envs.mdp import RESTART_SUFFIX, SLIP_PREFIX, Ending, Event
from rewardlab.limits import DEFAULT_TRACE
from rewardlab.web.fields import FIELDS
from rewardlab.web.routers.quiz import marks
from rewardlab.web.schemas import MetaOut

router = APIRouter(prefix="/api", tags=["meta"])


def constants() -> dict[str, int | float]:
    """Every number :mod:`rewardlab.limits` declares, by its name lower-cased."""
    return {
        name.lower(): value
        for name, value in vars(limits).items()
        if name.isupper() and isinstance(value, int | float)
    }


@router.get("/meta", response_model=MetaOut)
def meta() -> dict[str, Any]:
    """The lab's limits, learner table, schedules, event words and quiz marks, for the page."""
    return {
        "limits": {
            "fields": {name: bound.to_dict() for name, bound in FIELDS.items()},
            "constants": constants(),
        },
        "algorithms": [learner.to_dict() for learner in LEARNERS.values()],
        "schedules": list(SCHEDULES),
        "events": {event.label: event.message for event in Event},
        "endings": {ending.label: ending.words for ending in Ending},
        "slip_prefix": SLIP_PREFIX,
        "restart_suffix": RESTART_SUFFIX,
        "marks": marks(),
        "default_trace": DEFAULT_TRACE,
    }
