"""The server's token: every request but the health check must carry it (issue 31, item 1).

As Jupyter does: ``serve`` makes a random token (``secrets``, 192 bits) unless one is given,
and prints the page's URL with it (``http://HOST:PORT/?token=...``). Opening that URL exchanges
the token for an HttpOnly, SameSite=Strict cookie and redirects to the bare page; API clients
send ``Authorization: Bearer TOKEN``. Comparisons are constant-time
(``secrets.compare_digest``).

A request that changes state (any method but GET, HEAD, OPTIONS) authenticated by the cookie
alone must also come from the page's own origin (its ``Origin`` header names this host): a
SameSite cookie is still sent by another port of the same host, which is the same *site*.
"""

from __future__ import annotations

import json
import secrets
from http.cookies import SimpleCookie
from typing import Any
from urllib.parse import parse_qs, urlsplit

COOKIE = "baretether_token"
HEALTH_PATH = "/health"
SAFE_METHODS = ("GET", "HEAD", "OPTIONS")
TOKEN_BYTES = 24
"""``secrets.token_urlsafe(24)``: 192 random bits."""


def new_token() -> str:
    """A fresh random token (TOKEN_BYTES random bytes, URL-safe text)."""
    return secrets.token_urlsafe(TOKEN_BYTES)


def same(a: str | None, b: str) -> bool:
    """Constant-time equality of a presented token and the server's."""
    return a is not None and secrets.compare_digest(a.encode(), b.encode())


class TokenGate:
    """ASGI middleware: 401 without the token (module doc), 403 for a cookie-only request that
    changes state from another origin; ``/?token=TOKEN`` sets the cookie."""

    def __init__(self, app: Any, token: str) -> None:
        self.app, self.token = app, token

    async def __call__(self, scope: dict, receive: Any, send: Any) -> None:
        if scope["type"] != "http" or scope["path"] == HEALTH_PATH:
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope["headers"]}
        method = scope["method"]
        bearer = headers.get("authorization", "")
        if bearer.startswith("Bearer ") and same(bearer[7:].strip(), self.token):
            await self.app(scope, receive, send)
            return
        cookies = SimpleCookie()
        try:
            cookies.load(headers.get("cookie", ""))
        except Exception:  # a malformed Cookie header: as if none was sent
            cookies = SimpleCookie()
        cookie = cookies[COOKIE].value if COOKIE in cookies else None
        if same(cookie, self.token):
            if method not in SAFE_METHODS and not self._same_origin(headers):
                await _answer(send, 403, "a request from another origin cannot change anything")
                return
            await self.app(scope, receive, send)
            return
        query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
        given = query.get("token", [None])[0]
        if method == "GET" and scope["path"] == "/" and same(given, self.token):
            cookie_line = f"{COOKIE}={self.token}; HttpOnly; SameSite=Strict; Path=/"
            await send({"type": "http.response.start", "status": 303,
                        "headers": [(b"location", b"/"), (b"set-cookie", cookie_line.encode()),
                                    (b"cache-control", b"no-store")]})  # fmt: skip
            await send({"type": "http.response.body", "body": b""})
            return
        await _answer(
            send,
            401,
            "a token is needed: open the URL that `baretether serve` printed "
            "(http://HOST:PORT/?token=...), or send Authorization: Bearer TOKEN",
        )

    @staticmethod
    def _same_origin(headers: dict[str, str]) -> bool:
        """Whether the request's Origin (or, without one, its Referer) is this host."""
        source = headers.get("origin") or headers.get("referer")
        return bool(source) and urlsplit(source).netloc == headers.get("host", "")


async def _answer(send: Any, status: int, message: str) -> None:
    body = json.dumps({"detail": message}).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"),
                            (b"content-length", str(len(body)).encode())]})  # fmt: skip
    await send({"type": "http.response.body", "body": body})
