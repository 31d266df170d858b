"""The middleware that caps a request body's size.

The cap is :data:`rewardlab.limits.MAX_BODY_BYTES` unless an app's settings say otherwise.
"""

from __future__ import annotations

import json

from starlette.types import ASGIApp, Message, Receive, Scope, Send


class BodySizeLimit:
    """Answer 413 to any request whose body is larger than ``max_bytes``.

    The body is read here, before the app sees it, so a request over the limit is refused
    whole and no handler ever runs on half of it; bodies without a Content-Length (chunked
    uploads) are counted as they arrive.
    """

    def __init__(self, app: ASGIApp, max_bytes: int) -> None:
        self.app = app
        self.max_bytes = max_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope["headers"]).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.max_bytes:
            await self._refuse(send)
            return
        chunks: list[bytes] = []
        size = 0
        more = True
        while more:
            message = await receive()
            if message["type"] != "http.request":
                break
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > self.max_bytes:
                await self._refuse(send)
                return
            chunks.append(chunk)
            more = message.get("more_body", False)
        body = b"".join(chunks)
        whole: Message = {"type": "http.request", "body": body, "more_body": False}
        await self.app(scope, replay_once(whole, receive), send)

    async def _refuse(self, send: Send) -> None:
        message = (
            f"the request body is larger than {self.max_bytes} bytes; "
            "send a smaller map or fewer answers"
        )
        payload = json.dumps(
            {
                "detail": [{"loc": ["body"], "msg": message, "type": "too_large"}],
                "field": "body",
                "message": message,
            }
        ).encode()
        await send(
            {
                "type": "http.response.start",
                "status": 413,
                "headers": [
                    (b"content-type", b"application/json"),
                    (b"content-length", str(len(payload)).encode()),
                ],
            }
        )
        await send({"type": "http.response.body", "body": payload})


def replay_once(message: Message, receive: Receive) -> Receive:
    """A ``receive`` that hands the app ``message`` (a body already read) and then the rest."""
    delivered = False

    async def replay() -> Message:
        nonlocal delivered
        if delivered:
            return await receive()
        delivered = True
        return message

    return replay
