"""The web lab's edge: security headers, a Host allow-list, and JSON bodies only.

* Every response carries a Content-Security-Policy with no inline script or style (the page
  has none: one module script, one style sheet), ``X-Content-Type-Options: nosniff``,
  ``frame-ancestors 'none'`` (and ``X-Frame-Options: DENY`` for older browsers) and a
  referrer policy. The API docs pages (``/docs``, ``/redoc``) load FastAPI's viewer, which
  needs an inline bootstrap script and a CDN: they alone get a looser policy.
* A request whose ``Host`` is not one of the lab's names is refused (400) before any
  handler runs, so a page on another site cannot reach the lab through DNS rebinding. The
  names are the loopback names, the bind address and any configured ones.
* A body sent to the API must be ``application/json`` (else 415), and may not name a key
  twice (else 400 naming the key): JSON parsers disagree on which copy wins.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from typing import Any

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from rewardlab.web.bodysize import replay_once

CSP = "; ".join(
    (
        "default-src 'self'",
        "script-src 'self'",
        "style-src 'self'",
        "img-src 'self' data:",
        "connect-src 'self'",
        "font-src 'self'",
        "object-src 'none'",
        "base-uri 'none'",
        "form-action 'self'",
        "frame-ancestors 'none'",
    )
)
"""The page's policy: its own files only; images may also be ``data:`` (the favicon)."""
DOCS_CSP = "; ".join(
    (
        "default-src 'self'",
        "script-src 'self' 'unsafe-inline' https://cdn.jsdelivr.net",
        "style-src 'self' 'unsafe-inline' https://cdn.jsdelivr.net",
        "img-src 'self' data: https://fastapi.tiangolo.com",
        "worker-src 'self' blob:",
        "object-src 'none'",
        "base-uri 'none'",
        "frame-ancestors 'none'",
    )
)
"""FastAPI's Swagger UI and ReDoc pages only."""
DOCS_PATHS = ("/docs", "/redoc")
HEADERS = (
    (b"x-content-type-options", b"nosniff"),
    (b"x-frame-options", b"DENY"),
    (b"referrer-policy", b"no-referrer"),
    (b"cross-origin-opener-policy", b"same-origin"),
    (b"cross-origin-resource-policy", b"same-origin"),
)
LOOPBACK_NAMES = ("127.0.0.1", "localhost", "::1")
TEST_CLIENT_NAME = "testserver"
"""The Host Starlette's test client sends."""


def _error(status: int, field: str | None, message: str, kind: str) -> tuple[int, bytes]:
    loc = ["body", field] if field else ["header"]
    body = {"detail": [{"loc": loc, "msg": message, "type": kind}], "field": field}
    return status, json.dumps({**body, "message": message}).encode()


async def _send_error(send: Send, status: int, payload: bytes) -> None:
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", b"application/json"),
                (b"content-length", str(len(payload)).encode()),
            ],
        }
    )
    await send({"type": "http.response.body", "body": payload})


class SecurityHeaders:
    """Add the lab's security headers to every HTTP response."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        docs = str(scope.get("path", "")).startswith(DOCS_PATHS)
        policy = (DOCS_CSP if docs else CSP).encode()

        async def with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = [
                    (name, value)
                    for name, value in message.get("headers", [])
                    if name.lower() != b"content-security-policy"
                ]
                headers += [(b"content-security-policy", policy), *HEADERS]
                message = {**message, "headers": headers}
            await send(message)

        await self.app(scope, receive, with_headers)


def host_names(
    bind: str | None = None, extra: Iterable[str] = (), *, test_client: bool = False
) -> tuple[str, ...]:
    """The Host names a lab bound to ``bind`` answers: loopback, the address, ``extra``.

    ``test_client`` adds ``testserver``, the name Starlette's test client sends (the
    default :class:`~rewardlab.web.Settings` have it; the CLI's do not).
    """
    names = [*LOOPBACK_NAMES, *([TEST_CLIENT_NAME] if test_client else [])]
    if bind and bind not in ("0.0.0.0", "::"):
        names.append(bind)
    names += [name.strip().lower() for name in extra if name.strip()]
    return tuple(dict.fromkeys(names))


def _host_of(header: str) -> str:
    """``example.org:8000`` → ``example.org``; ``[::1]:8000`` → ``::1``."""
    header = header.strip().lower()
    if header.startswith("["):
        return header[1 : header.find("]")] if "]" in header else header
    return header.rsplit(":", 1)[0] if header.count(":") == 1 else header


class HostAllowList:
    """Refuse (400) a request whose ``Host`` header names none of ``names`` (``*``: any)."""

    def __init__(self, app: ASGIApp, names: Iterable[str]) -> None:
        self.app = app
        self.names = frozenset(name.lower() for name in names)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or "*" in self.names:
            await self.app(scope, receive, send)
            return
        header = dict(scope.get("headers", [])).get(b"host", b"").decode("latin-1")
        host = _host_of(header)
        if host not in self.names:
            message = (
                f"this lab does not answer to the host name {header[:60]!r}; open it at one "
                "of the addresses `rewardlab` printed when it started"
            )
            await _send_error(send, *_error(400, None, message, "host"))
            return
        await self.app(scope, receive, send)


class DuplicateKeyError(ValueError):
    def __init__(self, key: str) -> None:
        super().__init__(key)
        self.key = key


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    seen: dict[str, Any] = {}
    for key, value in pairs:
        if key in seen:
            raise DuplicateKeyError(key)
        seen[key] = value
    return seen


def duplicate_key(body: bytes) -> str | None:
    """The first key some object of the JSON ``body`` names twice, or None.

    A body that is not JSON at all is left to the app (which answers 400 in its own words).
    """
    try:
        json.loads(body, object_pairs_hook=_no_duplicates)
    except DuplicateKeyError as error:
        return error.key
    except ValueError:
        return None
    return None


class JsonBodies:
    """Bodies sent to ``/api`` must be JSON (415 otherwise) with each key once (400)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        path = str(scope.get("path", ""))
        if (
            scope["type"] != "http"
            or scope["method"] not in ("POST", "PUT", "PATCH")
            or not path.startswith("/api/")
        ):
            await self.app(scope, receive, send)
            return
        headers = dict(scope.get("headers", []))
        kind = headers.get(b"content-type", b"").split(b";")[0].strip().lower()
        # The body-size middleware outside this one has already read the whole body.
        message = await receive()
        body = message.get("body", b"") if message["type"] == "http.request" else b""
        if body and kind != b"application/json":
            shown = kind.decode("latin-1") or "no Content-Type"
            text = f"send the body as JSON with Content-Type: application/json (not {shown})"
            await _send_error(send, *_error(415, "body", text, "content_type"))
            return
        key = duplicate_key(body) if body else None
        if key is not None:
            text = f"the JSON body names the key {key[:40]!r} twice; send each field once"
            await _send_error(send, *_error(400, key[:40], text, "duplicate_key"))
            return
        await self.app(scope, replay_once(message, receive), send)


def install(app: Any, allowed_hosts: Iterable[str]) -> None:
    """Put the Host allow-list and the headers outermost (add after the other middleware)."""
    app.add_middleware(HostAllowList, names=tuple(allowed_hosts))
    app.add_middleware(SecurityHeaders)
