"""The dashboard's key. With one set (`LF_DASHBOARD_API_KEY`, or the file `LF_DASHBOARD_API_KEY_FILE` names: the
`dashboard.key` that `linguafluid credentials` writes), every path but /health asks for it:

- a browser opens `/?key=<key>` once: the answer sets an HttpOnly, SameSite=Strict cookie holding it and sends the
  browser on to the same path without the key in its address; the page, its scripts, its event stream and its
  frames then carry the cookie;
- a script sends `Authorization: Bearer <key>`, as to the embedder.

Anything else gets 401 with a line saying how to get in. Keys are compared in constant time. Without a key the
dashboard is open, which `python -m linguafluid.dashboard` allows on loopback only (`open_to_the_network`).
"""

from __future__ import annotations

import hmac
from urllib.parse import parse_qs, urlencode

from linguafluid.settings import is_loopback
from starlette.types import ASGIApp, Receive, Scope, Send

COOKIE = "lf_dashboard_key"
OPEN_PATHS = frozenset({"/health"})  # the container's healthcheck asks it, with no key
REFUSAL = (
    b"this dashboard needs its key: open /?key=<key> once in the browser (the key is dashboard.key in "
    b"$LF_CREDENTIALS_DIR, which `linguafluid credentials` prints), or send Authorization: Bearer <key>\n"
)


def open_to_the_network(host: str, key: str | None) -> bool:
    """Whether serving `host` with `key` would show the dashboard beyond this machine to anyone."""
    return not key and not is_loopback(host)


class KeyRequired:
    """Pure ASGI: lets through requests that carry `key` (cookie or bearer), turns `?key=` into the cookie."""

    def __init__(self, app: ASGIApp, key: str) -> None:
        self.app = app
        self.key = key.encode()

    def _matches(self, offered: str | None) -> bool:
        return offered is not None and hmac.compare_digest(offered.encode(), self.key)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope["path"] in OPEN_PATHS:
            await self.app(scope, receive, send)
            return
        headers = {name.lower(): value.decode("latin-1") for name, value in scope["headers"]}
        query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
        if "key" in query:
            await self._exchange(scope, send, query)
            return
        bearer = headers.get(b"authorization", "")
        cookie = _cookie(headers.get(b"cookie", ""))
        if self._matches(bearer.removeprefix("Bearer ").strip() or None) or self._matches(cookie):
            await self.app(scope, receive, send)
            return
        await _respond(send, 401, [(b"content-type", b"text/plain; charset=utf-8")], REFUSAL)

    async def _exchange(self, scope: Scope, send: Send, query: dict[str, list[str]]) -> None:
        """`?key=`: the cookie and a redirect to the same address without the key, or 401."""
        if not self._matches(query["key"][-1]):
            await _respond(send, 401, [(b"content-type", b"text/plain; charset=utf-8")], REFUSAL)
            return
        rest = urlencode({name: values for name, values in query.items() if name != "key"}, doseq=True)
        location = scope["path"] + (f"?{rest}" if rest else "")
        cookie = f"{COOKIE}={self.key.decode()}; HttpOnly; SameSite=Strict; Path=/"
        await _respond(send, 303, [(b"location", location.encode()), (b"set-cookie", cookie.encode())], b"")


def _cookie(header: str) -> str | None:
    """Our cookie's value in a Cookie header. Split by hand: the header holds every cookie of this host, whatever
    its port (another local app's too), and the standard library's parser drops them all at one it cannot read."""
    for part in header.split(";"):
        name, _, value = part.strip().partition("=")
        if name == COOKIE:
            return value.strip().strip('"')
    return None


async def _respond(send: Send, status: int, headers: list[tuple[bytes, bytes]], body: bytes) -> None:
    await send({"type": "http.response.start", "status": status, "headers": headers})
    await send({"type": "http.response.body", "body": body})
