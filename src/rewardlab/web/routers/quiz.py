"""The chapter's quiz (8.17): questions without answers, grading, stored attempts."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from rewardlab.lessons.quiz import MARK_BLANK, MARK_RIGHT, MARK_WRONG, QUESTIONS, grade
from rewardlab.web.deps import StoreDep
from rewardlab.web.errors import refusals
from rewardlab.web.schemas import AttemptListOut, GradeIn, GradeOut, QuizOut

router = APIRouter(prefix="/api/quiz", tags=["quiz"])


def marks() -> dict[str, float]:
    """What one answer scores, as the quiz and ``GET /api/meta`` send it."""
    return {"right": MARK_RIGHT, "wrong": MARK_WRONG, "blank": MARK_BLANK}


@router.get("", response_model=QuizOut)
def questions() -> dict[str, Any]:
    """The ten questions in the chapter's order, with their options but not the answers."""
    return {"questions": [q.public() for q in QUESTIONS], "marks": marks()}


@router.post(
    "/grade",
    response_model=GradeOut,
    responses=refusals(400, 422),
    description=(
        f"Score an attempt ({MARK_RIGHT:+g} right, {MARK_WRONG:+g} wrong, {MARK_BLANK:g} "
        "blank), store it, and explain each answer."
    ),
)
def grade_attempt(attempt: GradeIn, store: StoreDep) -> dict[str, Any]:
    result = grade(attempt.answers)
    stored = store.add_attempt(attempt.name.strip(), result.score, attempt.answers)
    return {**result.to_dict(), "attempt_id": stored.id}


@router.get("/attempts", response_model=AttemptListOut)
def attempts(store: StoreDep) -> dict[str, Any]:
    """The 20 most recent attempts, newest first."""
    return {"attempts": store.attempts()}
