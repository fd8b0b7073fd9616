"""Who is asking: a client is its API key where the request carries one (`LF_EMBEDDER_API_KEYS_FILE` gives each
client a key of its own), else its address. The routes read it (`client_of`) and hand it to the core explicitly:
the micro-batcher serves clients in turn, the spec registry counts each one's specs, and `cached` flags tell a
client only about texts it asked for itself (another client's requests stay private)."""

from __future__ import annotations

import hashlib
from collections import OrderedDict

from linguafluid.embedder.budget import begin_request
from starlette.requests import Request
from starlette.types import ASGIApp, Receive, Scope, Send

ANONYMOUS = ""  # the client of work that no request asked for (warm-up, tests of the core)


def bearer_token(headers: list[tuple[bytes, bytes]]) -> bytes | None:
    """The key of an `Authorization: Bearer <key>` header as the key itself: the scheme in any case, the spaces
    around the key dropped ("bearer  K" is K); None without such a header."""
    header = next((value for name, value in headers if name == b"authorization"), b"")
    scheme, _, token = header.strip().partition(b" ")
    return (token.strip() or None) if scheme.lower() == b"bearer" else None


class ClientIdentity:
    """Pure-ASGI: records the request's client in its scope state ("key:<digest>" from its bearer key, hashed: the
    key itself is never kept; or "host:<address>" without one). A client is its key however the header spells it,
    so that one key is one quota and one turn in the micro-batcher."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http":
            token = bearer_token(scope["headers"])
            if token:
                client = "key:" + hashlib.sha256(token).hexdigest()[:16]
            else:
                client = "host:" + str((scope.get("client") or ("",))[0])
            scope.setdefault("state", {})["client"] = client
            begin_request()  # the request's budget admission (budget.py)
        await self.app(scope, receive, send)


def client_of(request: Request) -> str:
    """The client ClientIdentity recorded for a request."""
    return str(getattr(request.state, "client", ANONYMOUS))


class SeenTexts:
    """Per client, the texts it has asked for (their hashes), bounded: at most `max_clients` clients (the least
    recent forgotten) and `max_texts` texts each (beyond, that client starts afresh). Forgetting only makes a flag
    say "not cached" where it was: never the reverse."""

    def __init__(self, max_clients: int = 256, max_texts: int = 100_000) -> None:
        self.max_clients = max_clients
        self.max_texts = max_texts
        self._seen: OrderedDict[str, set[int]] = OrderedDict()

    def mark(self, client: str, texts: list[str]) -> list[bool]:
        """Whether this client asked for each text before; every text counts as asked from now on."""
        seen = self._seen.pop(client, None)
        if seen is None or len(seen) + len(texts) > self.max_texts:
            seen = set()
        self._seen[client] = seen
        while len(self._seen) > self.max_clients:
            self._seen.popitem(last=False)
        before = []
        for text in texts:
            key = hash(text)
            before.append(key in seen)
            seen.add(key)
        return before
