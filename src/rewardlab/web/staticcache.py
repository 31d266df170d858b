"""The page's files, served from memory after their first read.

Starlette's :class:`~starlette.staticfiles.StaticFiles` looks each file up and streams it
through worker threads, the same threads the synchronous endpoints use; with a class
loading the page at once, the page's dozen small files queued behind quiz grading and
design saving. The files ship inside the package and do not change while the lab runs
(``index.html`` is read once at start for the same reason), so each is read once and then
answered from memory on the event loop, with an ``ETag`` for browsers' revalidation.
"""

from __future__ import annotations

import hashlib
import mimetypes
import os

import anyio.to_thread
from starlette.datastructures import Headers
from starlette.responses import Response
from starlette.staticfiles import StaticFiles
from starlette.types import Scope


class CachedStaticFiles(StaticFiles):
    """:class:`StaticFiles` that keeps each regular file it has served in memory."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        self._cache: dict[str, tuple[bytes, str, str]] = {}

    async def get_response(self, path: str, scope: Scope) -> Response:
        cached = self._cache.get(path)
        if cached is None and scope["method"] in ("GET", "HEAD"):
            cached = await anyio.to_thread.run_sync(self._read, path)
        if cached is None:
            return await super().get_response(path, scope)
        body, media_type, etag = cached
        headers = {"etag": etag, "cache-control": "no-cache"}
        if Headers(scope=scope).get("if-none-match") == etag:
            return Response(status_code=304, headers=headers)
        if scope["method"] == "HEAD":
            return Response(status_code=200, headers=headers, media_type=media_type)
        return Response(body, headers=headers, media_type=media_type)

    def _read(self, path: str) -> tuple[bytes, str, str] | None:
        full_path, stat = self.lookup_path(path)
        if stat is None or not os.path.isfile(full_path):
            return None
        with open(full_path, "rb") as file:
            body = file.read()
        media_type = mimetypes.guess_type(full_path)[0] or "application/octet-stream"
        if media_type.startswith("text/") or media_type.endswith("javascript"):
            media_type += "; charset=utf-8"
        etag = '"' + hashlib.sha256(body).hexdigest()[:32] + '"'
        entry = (body, media_type, etag)
        self._cache[path] = entry
        return entry
