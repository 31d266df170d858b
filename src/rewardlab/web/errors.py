"""The edge where errors become HTTP answers: one JSON shape for every 4xx.

Every refusal reads ``{"detail": [...], "field": "episodes", "message": "..."}`` so the
page can put the message next to the field it names.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse

from rewardlab.errors import RewardLabError


def _field(loc: Sequence[Any]) -> str | None:
    """The deepest named part of a pydantic location: ("body", "rewards", "goal") → "goal"."""
    names = [str(part) for part in loc if isinstance(part, str) and part != "body"]
    return names[-1] if names else None


def _refusal(status: int, field: str | None, message: str, detail: Any) -> JSONResponse:
    return JSONResponse(
        status_code=status, content={"detail": detail, "field": field, "message": message}
    )


async def _invalid_request(request: Request, error: Exception) -> JSONResponse:
    assert isinstance(error, RequestValidationError)
    problems = error.errors()
    first = problems[0] if problems else {"loc": (), "msg": "invalid request"}
    field = _field(first.get("loc", ()))
    if first.get("type") == "json_invalid":
        return _refusal(400, "body", "the request body is not valid JSON", _jsonable(problems))
    where = f"{field}: " if field else ""
    return _refusal(422, field, f"{where}{first['msg']}", _jsonable(problems))


async def _lab_error(request: Request, error: Exception) -> JSONResponse:
    assert isinstance(error, RewardLabError)
    detail = [{"loc": ["body", error.field], "msg": str(error), "type": type(error).__name__}]
    return _refusal(422, error.field, str(error), detail)


def _jsonable(problems: Any) -> Any:
    # pydantic puts the offending value (and sometimes an exception) in each problem;
    # keep only what JSON can carry.
    return [
        {key: problem[key] for key in ("type", "loc", "msg") if key in problem}
        for problem in problems
    ]


def install(app: FastAPI) -> None:
    app.add_exception_handler(RequestValidationError, _invalid_request)
    app.add_exception_handler(RewardLabError, _lab_error)
