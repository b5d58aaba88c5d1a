"""What keeps the studio the user's own: every request is checked before it reaches a route.

- The Host header must name the address the studio serves (127.0.0.1:PORT, or
  localhost:PORT): a page of another site whose name was made to resolve to 127.0.0.1
  (DNS rebinding) sends its own name, and is refused.
- Every request carries the token: in the address the studio prints (?token=...), which
  the first page load turns into a cookie, as Jupyter does; without it, refused.
- A request that changes anything (POST) must come from the studio's own page: its
  Origin header must be the studio's, and a browser's Sec-Fetch-Site must say
  same-origin. Another site's form or script is refused, token cookie or not.

Refusals are 403 with one line of text saying why; nothing else is told.
"""

from __future__ import annotations

import hmac
import secrets
from collections.abc import Awaitable, Callable, Iterable, MutableMapping
from dataclasses import dataclass
from http.cookies import SimpleCookie
from typing import Any
from urllib.parse import parse_qs

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
App = Callable[[Scope, Receive, Send], Awaitable[None]]

COOKIE = "afterimage-studio-token"
SAFE_METHODS = ("GET", "HEAD")


def new_token() -> str:
    return secrets.token_urlsafe(24)


@dataclass(frozen=True)
class Guard:
    """The studio's addresses (host:port as a browser sends them) and its token."""

    hosts: frozenset[str]
    token: str

    @staticmethod
    def serving(host: str, port: int, token: str) -> Guard:
        names = {host, "localhost"} if host == "127.0.0.1" else {host}
        shown = {f"[{name}]" if ":" in name else name for name in names}
        return Guard(frozenset(f"{name}:{port}" for name in shown), token)

    def origins(self) -> frozenset[str]:
        return frozenset(f"http://{host}" for host in self.hosts)

    def has_token(self, given: str | None) -> bool:
        return given is not None and hmac.compare_digest(given.encode(), self.token.encode())

    def refusal(self, method: str, headers: dict[str, str], query: str) -> str | None:
        """Why a request is refused, or None to let it through."""
        host = headers.get("host", "")
        if host not in self.hosts:
            return (
                f"Host {host!r} is not the studio's address ({', '.join(sorted(self.hosts))}):"
                " refused (DNS rebinding)"
            )
        if method not in SAFE_METHODS:
            origin = headers.get("origin")
            if origin not in self.origins():
                return f"a {method} from origin {origin!r}, not the studio's page: refused"
            if headers.get("sec-fetch-site", "same-origin") != "same-origin":
                return f"a {method} from another site: refused"
        cookie = SimpleCookie()
        try:
            cookie.load(headers.get("cookie", ""))
        except Exception:  # a malformed cookie header is no token
            cookie = SimpleCookie()
        morsel = cookie.get(COOKIE)
        if self.has_token(morsel.value if morsel is not None else None):
            return None
        if self.has_token(query_token(query)):
            return None
        return "no token: open the address the studio printed (…/?token=…)"


def query_token(query: str) -> str | None:
    values = parse_qs(query).get("token")
    return values[0] if values else None


def _headers(scope: Scope) -> dict[str, str]:
    pairs: Iterable[tuple[bytes, bytes]] = scope.get("headers", [])
    return {name.decode("latin-1").lower(): value.decode("latin-1") for name, value in pairs}


class GuardMiddleware:
    """ASGI middleware: the Guard's checks before every HTTP request reaches the app."""

    def __init__(self, app: App, guard: Guard) -> None:
        self.app = app
        self.guard = guard

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        query = scope.get("query_string", b"").decode("latin-1")
        why = self.guard.refusal(scope["method"], _headers(scope), query)
        if why is None:
            await self.app(scope, receive, send)
            return
        body = f"afterimage-video studio: {why}\n".encode()
        await send(
            {
                "type": "http.response.start",
                "status": 403,
                "headers": [
                    (b"content-type", b"text/plain; charset=utf-8"),
                    (b"content-length", str(len(body)).encode()),
                ],
            }
        )
        await send({"type": "http.response.body", "body": body})
