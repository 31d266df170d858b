"""Classroom mode: students join with a name, a signed cookie says who they are.

No passwords: a student types a name and gets a cookie signed with the lab's secret
(:mod:`itsdangerous`), which the lab reads on every request (:class:`StudentSession`) and
trusts because nobody without the secret can make one. A student sees their own quiz
attempts and designs and the designs the teacher shared, and cannot read or overwrite
anyone else's. The mini project ("Robot Path Learner") is a training run on the class map
that the server scores itself: the greedy walk's return, its steps, and whether it is
optimal.
"""

from __future__ import annotations

import dataclasses
import hmac
import os
import secrets
from importlib.resources import files
from pathlib import Path
from typing import Annotated, Any

from fastapi import APIRouter, Depends, FastAPI, HTTPException, Request, Response
from itsdangerous import BadSignature, URLSafeTimedSerializer
from pydantic import Field
from starlette.types import ASGIApp, Receive, Scope, Send

from rewardlab.limits import NAME_LENGTH, SESSION_DAYS
from rewardlab.store import Store, Student
from rewardlab.store.db import data_dir
from rewardlab.web.deps import PoolDep, StoreDep
from rewardlab.web.errors import refusals
from rewardlab.web.pool import Job, client_key
from rewardlab.web.schemas import NAME, StudentOut, SubmissionOut, SubmitIn, _Strict

COOKIE = "rewardlab_student"
SECRET_VARIABLE = "REWARDLAB_SESSION_SECRET"
TOKEN_VARIABLE = "REWARDLAB_TEACHER_TOKEN"
SECRET_FILE = "session-secret"


def session_secret(explicit: str | None = None) -> str:
    """The secret that signs cookies: given, ``$REWARDLAB_SESSION_SECRET``, or kept on disk.

    The one on disk is made once (owner-only) in the lab's data directory, so a restart or a
    second worker signs and reads the same cookies.
    """
    if explicit:
        return explicit
    from_environment = os.environ.get(SECRET_VARIABLE)
    if from_environment:
        return from_environment
    path = data_dir() / SECRET_FILE
    try:
        return path.read_text(encoding="ascii").strip()
    except FileNotFoundError:
        pass
    path.parent.mkdir(parents=True, exist_ok=True)
    fresh = secrets.token_urlsafe(32)
    try:
        handle = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except FileExistsError:  # another worker made it first: use theirs
        return Path(path).read_text(encoding="ascii").strip()
    with os.fdopen(handle, "w", encoding="ascii") as file:
        file.write(fresh)
    return fresh


class Signer:
    """Makes and reads the students' cookies."""

    def __init__(self, secret: str) -> None:
        self._serializer = URLSafeTimedSerializer(secret, salt="rewardlab-student")

    def sign(self, student_id: int) -> str:
        return self._serializer.dumps(student_id)

    def read(self, cookie: str) -> int | None:
        try:
            value = self._serializer.loads(cookie, max_age=SESSION_DAYS * 86_400)
        except BadSignature:
            return None
        return value if isinstance(value, int) and not isinstance(value, bool) else None


class StudentSession:
    """Put the signed-in student's id (or None) in ``request.state.student``."""

    def __init__(self, app: ASGIApp, signer: Signer | None) -> None:
        self.app = app
        self.signer = signer

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http":
            student = None
            if self.signer is not None:
                cookie = _cookie(scope, COOKIE)
                student = self.signer.read(cookie) if cookie else None
            scope.setdefault("state", {})["student"] = student
        await self.app(scope, receive, send)


def _cookie(scope: Scope, name: str) -> str | None:
    for key, value in scope.get("headers", []):
        if key == b"cookie":
            for part in value.decode("latin-1").split(";"):
                key_text, _, cookie = part.strip().partition("=")
                if key_text == name:
                    return str(cookie)
    return None


def is_classroom(request: Request) -> bool:
    return bool(request.app.state.settings.classroom)


def student_id(request: Request) -> int | None:
    """The signed-in student's id, or None (always None outside classroom mode)."""
    return getattr(request.state, "student", None) if is_classroom(request) else None


def _signed_in(request: Request, store: StoreDep) -> Student:
    found = student_id(request)
    student = store.student(found) if found is not None else None
    if student is None:
        raise HTTPException(
            401, detail="join the class first: type your name at the top of the page"
        )
    return student


def signed_in_student(request: Request, store: Store) -> Student | None:
    """In classroom mode the signed-in student (401 if none); outside it, None."""
    return _signed_in(request, store) if is_classroom(request) else None


SignedIn = Annotated[Student, Depends(_signed_in)]
"""The student a request comes from; 401 when nobody has joined."""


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
    from rewardlab.web.routers.train import run_training
    from rewardlab.web.schemas import TrainIn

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
    )
    return submission_out(saved, student.name)


def submission_out(saved: Any, name: str) -> dict[str, Any]:
    return {
        "id": saved.id,
        "student": name,
        "map": saved.map,
        "algo": saved.algo,
        "episodes": saved.episodes,
        "total_return": saved.total_return,
        "steps": saved.steps,
        "reached_goal": saved.reached_goal,
        "optimal": saved.optimal,
        "created_at": saved.created_at,
    }


@router.get("/submissions", response_model=list[SubmissionOut], responses=refusals(401, 404))
def my_submissions(student: SignedIn, store: StoreDep) -> list[dict[str, Any]]:
    """This student's own submissions, newest first."""
    return [submission_out(s, student.name) for s in store.submissions(student_id=student.id)]


def teacher_token_ok(request: Request) -> bool:
    """Whether the request carries the teacher's token (``Authorization: Bearer …``)."""
    token = request.app.state.settings.teacher_token
    header = request.headers.get("authorization", "")
    scheme, _, given = header.partition(" ")
    if not token or scheme.lower() != "bearer" or not given:
        return False
    return hmac.compare_digest(given.strip().encode(), token.encode())


def install(app: FastAPI) -> None:
    """The classroom's routes, the teacher's page and the student session, on any app.

    Outside classroom mode the routes answer 404 and no cookie is read.
    """
    from fastapi.responses import HTMLResponse

    from rewardlab.web.routers import teacher

    settings = app.state.settings
    signer = Signer(session_secret(settings.session_secret)) if settings.classroom else None
    app.state.signer = signer
    app.include_router(router)
    app.include_router(teacher.router)
    page = (files("rewardlab.web") / "static" / "teacher.html").read_text(encoding="utf-8")

    @app.get("/teacher", response_class=HTMLResponse, include_in_schema=False)
    async def teacher_page() -> str:
        if not settings.classroom:
            raise HTTPException(404, detail="this lab serves one learner; there is no class")
        return page

    app.add_middleware(StudentSession, signer=signer)


CLASSROOM_VARIABLE = "REWARDLAB_CLASSROOM"
HOSTS_VARIABLE = "REWARDLAB_ALLOWED_HOSTS"
MAP_VARIABLE = "REWARDLAB_CLASS_MAP"
TRAIN_WORKERS_VARIABLE = "REWARDLAB_TRAIN_WORKERS"


def settings_from_environment() -> Any:
    """The settings ``rewardlab classroom`` hands its workers through the environment."""
    from rewardlab.web.settings import Settings

    hosts = tuple(h for h in os.environ.get(HOSTS_VARIABLE, "").split(",") if h)
    settings = Settings(
        classroom=os.environ.get(CLASSROOM_VARIABLE) == "1",
        teacher_token=os.environ.get(TOKEN_VARIABLE) or None,
        session_secret=os.environ.get(SECRET_VARIABLE) or None,
        class_map=os.environ.get(MAP_VARIABLE) or "classroom",
        train_workers=int(os.environ.get(TRAIN_WORKERS_VARIABLE) or 0),
    )
    return dataclasses.replace(settings, allowed_hosts=hosts) if hosts else settings


def app_from_environment() -> FastAPI:
    """The app factory each ``rewardlab classroom`` worker process calls."""
    from rewardlab.web.app import create_app

    return create_app(settings_from_environment())
