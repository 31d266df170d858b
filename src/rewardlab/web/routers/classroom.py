"""Classroom mode's routes: join with a name, who am I, leave, hand in the mini project.

Outside classroom mode every route here answers 404. The session itself (the signed
cookie, who a request comes from) lives in :mod:`rewardlab.web.classroom`.
"""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Depends, HTTPException, Request, Response
from pydantic import Field

from rewardlab.limits import NAME_LENGTH, SESSION_DAYS
from rewardlab.web.classroom import COOKIE, SignedIn, Signer, is_classroom, submission_out
from rewardlab.web.deps import PoolDep, StoreDep
from rewardlab.web.errors import refusals
from rewardlab.web.pool import Job, client_key
from rewardlab.web.routers.train import run_training
from rewardlab.web.schemas import NAME, StudentOut, SubmissionOut, SubmitIn, TrainIn, _Strict


def _classroom_only(request: Request) -> None:
    if not is_classroom(request):
        raise HTTPException(404, detail="this lab serves one learner; there is no class to join")


router = APIRouter(prefix="/api/class", tags=["classroom"], dependencies=[Depends(_classroom_only)])


class JoinIn(_Strict):
    name: str = Field(..., min_length=1, max_length=NAME_LENGTH, pattern=NAME)


@router.post("/join", response_model=StudentOut, responses=refusals(400, 404, 409, 422))
def join(spec: JoinIn, request: Request, response: Response, store: StoreDep) -> dict[str, Any]:
    """Join the class with a name (no password); a signed cookie remembers the student."""
    student = store.add_student(spec.name.strip())
    signer: Signer = request.app.state.signer
    response.set_cookie(
        COOKIE,
        signer.sign(student.id),
        max_age=SESSION_DAYS * 86_400,
        httponly=True,
        samesite="strict",
        secure=request.url.scheme == "https",
    )
    return {"id": student.id, "name": student.name}


@router.get("/me", response_model=StudentOut, responses=refusals(401, 404))
def me(student: SignedIn) -> dict[str, Any]:
    """Who this browser has joined as (401: nobody yet)."""
    return {"id": student.id, "name": student.name}


@router.post("/leave", status_code=204, responses=refusals(404))
def leave(response: Response) -> Response:
    """Forget this browser's student (the student's work stays for the teacher)."""
    response = Response(status_code=204)
    response.delete_cookie(COOKIE, httponly=True, samesite="strict")
    return response


@router.post(
    "/submit", response_model=SubmissionOut, responses=refusals(400, 401, 404, 422, 429, 503)
)
async def submit(
    spec: SubmitIn, request: Request, student: SignedIn, store: StoreDep, pool: PoolDep
) -> dict[str, Any]:
    """The mini project: train a robot on the class map and hand in its greedy walk."""
    class_map = request.app.state.settings.class_map
    run = TrainIn(map=class_map, trace=0, **spec.model_dump())

    def work(job: Job) -> dict[str, Any]:
        return run_training(run, job)

    result = await pool.run(client_key(request), work, request)
    rollout = result.get("rollout") or {}
    saved = store.add_submission(
        student.id,
        class_map,
        run.algo,
        run.episodes,
        float(rollout.get("total_reward", 0.0)),
        int(rollout.get("steps", 0)),
        bool(rollout.get("reached_goal", False)),
        bool(result.get("optimal")),
        str(rollout.get("ending", "")),
    )
    return submission_out(saved, student.name)


@router.get("/submissions", response_model=list[SubmissionOut], responses=refusals(401, 404))
def my_submissions(student: SignedIn, store: StoreDep) -> list[dict[str, Any]]:
    """This student's own submissions, newest first."""
    return [submission_out(s, student.name) for s in store.submissions(student_id=student.id)]
