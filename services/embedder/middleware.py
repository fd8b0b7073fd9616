"""Pure-ASGI middleware (BaseHTTPMiddleware would cost more than the cached hot path itself)."""

from __future__ import annotations

import asyncio
import hmac
import json
import time

from linguafluid.embedder.callers import bearer_token
from linguafluid.embedder.metrics import EmbedderMetrics
from starlette.types import ASGIApp, Message, Receive, Scope, Send

KNOWN_PATHS = frozenset(
    {"/reward", "/embed", "/v1/embeddings", "/v1/specs", "/models", "/health", "/ready", "/metrics"}
)


def path_label(path: str) -> str:
    """The route a path belongs to, for metrics: spec ids are folded into `{id}` (no label per spec)."""
    if path in KNOWN_PATHS:
        return path
    parts = path.split("/")  # "", "v1", "specs", id, [action]
    if len(parts) in (4, 5) and parts[1:3] == ["v1", "specs"] and parts[3]:
        action = parts[4] if len(parts) == 5 else None
        if action in (None, "rewards", "check"):
            return "/v1/specs/{id}" + (f"/{action}" if action else "")
    return "other"


async def _send_error(send: Send, status: int, type_: str, message: str, headers: list | None = None) -> None:
    body = json.dumps({"error": {"type": type_, "message": message}}).encode()
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", b"application/json"),
                (b"content-length", str(len(body)).encode()),
                *(headers or []),
            ],
        }
    )
    await send({"type": "http.response.body", "body": body})


async def _send_413(send: Send, limit: int) -> None:
    await _send_error(send, 413, "payload_too_large", f"request body exceeds {limit} bytes")


OPEN_PATHS = frozenset({"/health", "/ready"})  # the probes an orchestrator calls without credentials


class ApiKeyCheck:
    """With keys set, every path but the probes needs `Authorization: Bearer <one of them>`: the API, the spec
    routes, /metrics and the docs alike. Checked before anything reads the body, so a request without a key learns
    nothing from how its body would have been parsed."""

    def __init__(self, app: ASGIApp, api_keys: list[str]) -> None:
        self.app = app
        self.expected = [key.encode() for key in api_keys]

    def _known(self, token: bytes) -> bool:
        # every key compared, in constant time each: how long a refusal takes says nothing of which key is near
        return sum(hmac.compare_digest(token, key) for key in self.expected) > 0

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if not self.expected or scope["type"] != "http" or scope["path"] in OPEN_PATHS:
            await self.app(scope, receive, send)
            return
        token = bearer_token(scope["headers"])
        if token is None or not self._known(token):
            challenge = [(b"www-authenticate", b"Bearer")]
            await _send_error(send, 401, "unauthorized", "missing or wrong API key", challenge)
            return
        await self.app(scope, receive, send)


class BodySizeLimit:
    """Rejects bodies over `max_bytes` with 413: by Content-Length up front, or by reading a streamed body."""

    def __init__(self, app: ASGIApp, max_bytes: int) -> None:
        self.app = app
        self.max_bytes = max_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        for name, value in scope["headers"]:
            if name == b"content-length" and value.isdigit() and int(value) > self.max_bytes:
                await _send_413(send, self.max_bytes)
                return
        if any(name == b"content-length" for name, _ in scope["headers"]):
            await self.app(scope, receive, send)
            return
        # A streamed body of unknown length: read it up to the limit first, then replay it to the app.
        chunks: list[bytes] = []
        received = 0
        while True:
            message = await receive()
            if message["type"] != "http.request":
                break
            chunks.append(message.get("body", b""))
            received += len(chunks[-1])
            if received > self.max_bytes:
                await _send_413(send, self.max_bytes)
                return
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if replayed:
                return await receive()
            replayed = True
            return {"type": "http.request", "body": body, "more_body": False}

        await self.app(scope, replay, send)


class RequestMetrics:
    """Counts requests by path and status and observes their latency."""

    def __init__(self, app: ASGIApp, metrics: EmbedderMetrics) -> None:
        self.app = app
        self.metrics = metrics

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        path = path_label(scope["path"])
        status = 500
        start = time.perf_counter()

        async def recording_send(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = message["status"]
            await send(message)

        try:
            await self.app(scope, receive, recording_send)
        finally:
            self.metrics.latency.labels(path).observe(time.perf_counter() - start)
            self.metrics.requests.labels(path, str(status)).inc()


class CancelOnDisconnect:
    """Cancels a request whose client hangs up before its answer: its waiting texts leave the micro-batcher's queue
    (`batching.py`) instead of being encoded for nobody. Once the request's body is read, the app asks for nothing
    more, so the only message left for the connection to deliver is its end, which this waits for beside the app."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app
        self.cancelled = 0  # requests cancelled because their client had gone

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        body_read = asyncio.Event()

        async def tracked_receive() -> Message:
            message = await receive()
            if message["type"] != "http.request" or not message.get("more_body", False):
                body_read.set()
            return message

        app = asyncio.ensure_future(self.app(scope, tracked_receive, send))

        async def watch() -> None:
            await body_read.wait()
            while (await receive())["type"] != "http.disconnect":
                pass
            if not app.done():
                self.cancelled += 1
                app.cancel()

        watcher = asyncio.ensure_future(watch())
        try:
            await app
        except asyncio.CancelledError:
            if not watcher.done():  # cancelled from outside (shutdown), not by a hang-up
                raise
        finally:
            watcher.cancel()
