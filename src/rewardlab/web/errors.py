"""The edge where errors become HTTP answers: one JSON shape for every 4xx.

Every refusal reads ``{"detail": [...], "field": "episodes", "message": "..."}`` so the
page can put the message next to the field it names. A wrong method gets 405 with an
``Allow`` header listing every method the app's routes take for that path (Starlette's own
lists only the first route's, since each included router is matched on its own).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from fastapi.routing import iter_route_contexts
from starlette.exceptions import HTTPException

from rewardlab.errors import RewardLabError
from rewardlab.web.schemas import ErrorOut

_ALLOW = {
    "Allow": {
        "description": "Every method this path takes",
        "required": True,
        "schema": {"type": "string"},
    }
}
REFUSALS: dict[int, dict[str, Any]] = {
    400: {"model": ErrorOut, "description": "The body is not valid JSON"},
    404: {"model": ErrorOut, "description": "Nothing by that name or id; `field` names it"},
    405: {"model": ErrorOut, "description": "Not a method this path takes", "headers": _ALLOW},
    413: {"model": ErrorOut, "description": "The body is larger than 64 KiB"},
    422: {"model": ErrorOut, "description": "A field breaks a rule or limit; `field` names it"},
}
"""Every refusal the app can answer, for the OpenAPI schema; all carry :class:`ErrorOut`."""


def refusals(*statuses: int) -> dict[int | str, dict[str, Any]]:
    """The OpenAPI ``responses`` entries for ``statuses``, to declare on an operation."""
    return {status: REFUSALS[status] for status in statuses}


def _field(loc: Sequence[Any]) -> str | None:
    """The deepest named part of a pydantic location: ("body", "rewards", "goal") → "goal"."""
    names = [str(part) for part in loc if isinstance(part, str) and part != "body"]
    return names[-1] if names else None


def _refusal(
    status: int,
    field: str | None,
    message: str,
    detail: Any,
    headers: dict[str, str] | None = None,
) -> JSONResponse:
    return JSONResponse(
        status_code=status,
        content={"detail": detail, "field": field, "message": message},
        headers=headers,
    )


def allowed_methods(app: FastAPI, path: str) -> set[str]:
    """Every method some route of ``app`` answers at ``path`` (mounts excluded)."""
    methods: set[str] = set()
    for route in iter_route_contexts(app.routes):
        regex = getattr(route, "path_regex", None)
        if route.methods and regex is not None and regex.match(path):
            methods |= route.methods
    return methods


async def _http_error(request: Request, error: Exception) -> JSONResponse:
    assert isinstance(error, HTTPException)
    headers = dict(error.headers or {})
    message = str(error.detail)
    field: str | None = None
    if error.status_code == 405:
        methods = allowed_methods(request.app, request.scope["path"])
        if methods:
            headers["Allow"] = ", ".join(sorted(methods))
        allow = headers.get("Allow", "")
        message = f"{request.method} is not allowed here; use {allow or 'another path'}"
    elif error.status_code == 404 and len(request.path_params) == 1:
        # A route matched, so the one thing that can be missing is what its parameter names.
        field = next(iter(request.path_params))
    detail = [{"loc": ["path", field] if field else ["path"], "msg": message, "type": "http"}]
    return _refusal(error.status_code, field, message, detail, headers or None)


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
    app.add_exception_handler(HTTPException, _http_error)
    app.add_exception_handler(RewardLabError, _lab_error)
