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
from pathlib import Path
from typing import Annotated, Any

from fastapi import Depends, HTTPException, Request
from itsdangerous import BadSignature, URLSafeTimedSerializer
from starlette.types import ASGIApp, Receive, Scope, Send

from rewardlab.limits import SESSION_DAYS
from rewardlab.store import Store, Student
from rewardlab.store.db import data_dir
from rewardlab.web.deps import StoreDep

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
        "ending": saved.ending,
        "optimal": saved.optimal,
        "created_at": saved.created_at,
    }


def teacher_token_ok(request: Request) -> bool:
    """Whether the request carries the teacher's token (``Authorization: Bearer …``)."""
    token = request.app.state.settings.teacher_token
    header = request.headers.get("authorization", "")
    scheme, _, given = header.partition(" ")
    if not token or scheme.lower() != "bearer" or not given:
        return False
    return hmac.compare_digest(given.strip().encode(), token.encode())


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
