"""The dashboard's key. With one set (`LF_DASHBOARD_API_KEY`, or the file `LF_DASHBOARD_API_KEY_FILE` names: the
`dashboard.key` that `linguafluid credentials` writes), every path but /health asks for it:

- a browser opens `/?key=<key>` once: the answer sets an HttpOnly, SameSite=Strict session cookie and sends the
  browser on to the same path without the key in its address; the page, its scripts, its event stream and its
  frames then carry the cookie. The cookie is not the key: a random session id that only this dashboard process
  knows, for SESSION_SECONDS, named after the dashboard's port. (A browser sends a host's cookies to every port of
  it: a server on another port that reads this one learns a session of this dashboard, not the key, and not for
  good.)
- a script sends `Authorization: Bearer <key>`, as to the embedder.

Anything else gets 401 with a line saying how to get in. Keys are compared in constant time. Without a key the
dashboard is open, which `python -m linguafluid.dashboard` allows on loopback only (`open_to_the_network`).
"""

from __future__ import annotations

import hmac
import secrets
import time
from collections import OrderedDict
from urllib.parse import parse_qs, urlencode

from linguafluid.settings import is_loopback
from starlette.types import ASGIApp, Receive, Scope, Send

COOKIE = "lf_dashboard_session"  # + "_<port>": two dashboards on one host keep their own
SESSION_SECONDS = 12 * 3600
MAX_SESSIONS = 1024  # beyond it the oldest session ends: `?key=` is all a flood of them can ask for, with the key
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
        self._sessions: OrderedDict[str, float] = OrderedDict()  # session id -> when it ends (monotonic)

    def _matches(self, offered: str | None) -> bool:
        return offered is not None and hmac.compare_digest(offered.encode(), self.key)

    def _in_session(self, offered: str | None) -> bool:
        # dict lookups by the id: the ids are 256 random bits, which a timing probe cannot guess byte by byte
        ends = self._sessions.get(offered) if offered else None
        if offered is None or ends is None:
            return False
        if ends < time.monotonic():
            del self._sessions[offered]
            return False
        return True

    def _new_session(self) -> str:
        while len(self._sessions) >= MAX_SESSIONS:
            self._sessions.popitem(last=False)
        session = secrets.token_urlsafe(32)
        self._sessions[session] = time.monotonic() + SESSION_SECONDS
        return session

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
        cookie = _cookie(headers.get(b"cookie", ""), cookie_name(scope))
        if self._matches(bearer.removeprefix("Bearer ").strip() or None) or self._in_session(cookie):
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
        cookie = (
            f"{cookie_name(scope)}={self._new_session()}; HttpOnly; SameSite=Strict; Path=/; Max-Age={SESSION_SECONDS}"
        )
        await _respond(send, 303, [(b"location", location.encode()), (b"set-cookie", cookie.encode())], b"")


def cookie_name(scope: Scope) -> str:
    """The session cookie of the dashboard serving on this port."""
    server = scope.get("server")
    return f"{COOKIE}_{server[1]}" if server and server[1] else COOKIE


def _cookie(header: str, wanted: str) -> str | None:
    """Our cookie's value in a Cookie header. Split by hand: the header holds every cookie of this host, whatever
    its port (another local app's too), and the standard library's parser drops them all at one it cannot read."""
    for part in header.split(";"):
        name, _, value = part.strip().partition("=")
        if name == wanted:
            return value.strip().strip('"')
    return None


async def _respond(send: Send, status: int, headers: list[tuple[bytes, bytes]], body: bytes) -> None:
    await send({"type": "http.response.start", "status": status, "headers": headers})
    await send({"type": "http.response.body", "body": body})
