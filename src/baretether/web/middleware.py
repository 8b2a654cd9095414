"""The web server's request guards: a bounded request body and the Host headers it answers
(the token gate is :mod:`baretether.web.auth`)."""

from __future__ import annotations

from typing import Any

MAX_BODY_BYTES = 1 << 20
"""Largest request body (a mission is a few kB; this bounds what a request can make us parse)."""
LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "::1")


class BodyLimit:
    """ASGI middleware: a request body longer than ``limit`` bytes gets 413, counted as it
    arrives (a missing or false Content-Length does not get around it)."""

    def __init__(self, app: Any, limit: int = MAX_BODY_BYTES) -> None:
        self.app, self.limit = app, limit

    async def __call__(self, scope: dict, receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.limit:
            await _reply_413(send)
            return
        seen = 0

        async def counted() -> dict:
            nonlocal seen
            message = await receive()
            seen += len(message.get("body", b""))
            if seen > self.limit:
                raise _BodyTooLargeError
            return message

        try:
            await self.app(scope, counted, send)
        except _BodyTooLargeError:
            await _reply_413(send)


class _BodyTooLargeError(Exception):
    pass


async def _reply_413(send: Any) -> None:
    body = b'{"detail": "request body too large"}'
    headers = [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
    await send({"type": "http.response.start", "status": 413, "headers": headers})
    await send({"type": "http.response.body", "body": body})


def allowed_hosts(bound: str) -> list[str]:
    """Host headers the server answers: the loopback names when bound to loopback (a page on
    another site cannot reach it by DNS rebinding), else the bound address too; "*" only for a
    wildcard bind (0.0.0.0, ::), which the user chose to expose."""
    if bound in ("0.0.0.0", "::"):
        return ["*"]
    return sorted({*LOOPBACK_HOSTS, bound})
