"""The dashboard's HTTP side: one page, its scripts (plotly.js from the `plotly` package: nothing from a CDN), a
server-sent event stream, the latest frame per worker, and a JSON snapshot.

GET /               the page
GET /events         text/event-stream: `snapshot` first, then `workers`, `worker-gone`, `frame`, `progress`
                    (503 beyond `HubLimits.browsers` open streams; each ends after `HubLimits.stream_s`, and the
                    browser reconnects)
GET /api/state      the snapshot as JSON (workers, runs)
GET /frames/{id}    the worker's latest frame (404 until one arrived)
GET /health         {"status": "ok", "browsers": N, "dropped": N}

With a key (`LF_DASHBOARD_API_KEY[_FILE]`), all but /health ask for it: `linguafluid.dashboard.access`.
"""

from __future__ import annotations

import asyncio
import json
import time
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager
from importlib import resources
from pathlib import Path
from typing import Any

import zenoh
from fastapi import FastAPI, HTTPException, Request
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, Response, StreamingResponse
from linguafluid.dashboard.access import KeyRequired
from linguafluid.dashboard.bridge import ZenohBridge
from linguafluid.dashboard.hub import Event, Hub
from starlette.types import ASGIApp, Message, Receive, Scope, Send

STATIC = Path(__file__).resolve().parent / "static"
KEEPALIVE_S = 10.0  # a comment line this often: proxies keep the stream open, and a gone browser is noticed
RECONNECT_MS = 2000  # what the browser's EventSource waits before reconnecting


def plotly_bundle() -> Path:
    """plotly.min.js as the `plotly` wheel ships it."""
    bundle = resources.files("plotly") / "package_data" / "plotly.min.js"
    path = Path(str(bundle))
    if not path.is_file():
        raise FileNotFoundError(f"plotly.min.js not found in the plotly package ({path}); reinstall plotly")
    return path


# The page loads and runs only what this server sends. Inline styles are allowed: plotly.js sets its own (a
# `default-src 'self'` alone blocks them, measured in chromium); a style runs no script.
# frame-ancestors 'none': no other page may frame the dashboard (clickjacking)
CONTENT_SECURITY_POLICY = "default-src 'self'; style-src 'self' 'unsafe-inline'; frame-ancestors 'none'"
SECURITY_HEADERS = [
    (b"content-security-policy", CONTENT_SECURITY_POLICY.encode()),
    (b"x-content-type-options", b"nosniff"),
]


class SecurityHeaders:
    """Pure ASGI: every response says that the page runs only this server's own scripts, and is not sniffed."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        async def with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                message["headers"] = [*message.get("headers", []), *SECURITY_HEADERS]
            await send(message)

        await self.app(scope, receive, with_headers if scope["type"] == "http" else send)


def sse(event: Event) -> str:
    return f"event: {event.kind}\ndata: {json.dumps(event.data, separators=(',', ':'))}\n\n"


def create_app(
    open_session: Callable[[], zenoh.Session] | None = None, hub: Hub | None = None, api_key: str | None = None
) -> FastAPI:
    """The app; `open_session` gives the Zenoh session it subscribes on (None: no Zenoh, a hub fed by the caller);
    with `api_key`, every path but /health asks for it (`linguafluid.dashboard.access`)."""
    hub = hub or Hub()
    plotly_path = plotly_bundle()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        hub.start()  # before the bridge: the liveliness history it replays at once must find the hub running
        session = open_session() if open_session is not None else None
        bridge = ZenohBridge(session, hub) if session is not None else None
        if bridge is not None:
            hub.on_watchers(bridge.watch_frames)
        try:
            yield
        finally:
            await hub.stop()
            if bridge is not None:
                bridge.close()
            if session is not None:
                session.close()

    app = FastAPI(title="LinguaFluid dashboard", lifespan=lifespan)
    app.state.hub = hub
    if api_key:
        app.add_middleware(KeyRequired, key=api_key)
    app.add_middleware(SecurityHeaders)  # added last, so outermost: the 401s carry the headers too

    @app.get("/", response_class=HTMLResponse)
    async def page() -> FileResponse:
        return FileResponse(STATIC / "index.html", media_type="text/html")

    @app.get("/static/plotly.min.js")
    async def plotly_js() -> FileResponse:
        return FileResponse(plotly_path, media_type="text/javascript", headers={"Cache-Control": "max-age=86400"})

    @app.get("/static/{name}")
    async def static(name: str) -> FileResponse:
        path = STATIC / name
        if name not in {p.name for p in STATIC.iterdir()} or not path.is_file():
            raise HTTPException(404, f"no static file {name!r}")
        return FileResponse(path)

    @app.get("/api/state")
    async def state() -> Response:
        return Response(hub.snapshot_json(), media_type="application/json")

    @app.get("/health")
    async def health() -> dict[str, Any]:
        return {"status": "ok", "browsers": len(hub.clients), "dropped": hub.dropped_clients}

    @app.get("/frames/{worker}")
    async def frame(worker: str) -> Response:
        latest = hub.frames.get(worker)
        if latest is None:
            raise HTTPException(404, f"no frame from worker {worker!r} yet")
        return Response(latest.image, media_type="image/png", headers={"Cache-Control": "no-store"})

    @app.get("/events", response_model=None)
    async def events(request: Request) -> StreamingResponse | JSONResponse:
        client = hub.connect()
        if client is None:
            message = f"{hub.limits.browsers} browsers are watching already; retry later"
            return JSONResponse({"error": message}, status_code=503, headers={"Retry-After": "10"})

        async def stream() -> AsyncIterator[str]:
            ends = time.monotonic() + hub.limits.stream_s  # no stream holds its slot for good
            try:
                yield f"retry: {RECONNECT_MS}\n\n"
                yield f"event: snapshot\ndata: {hub.snapshot_json()}\n\n"
                while not client.dropped and (left := ends - time.monotonic()) > 0:
                    try:
                        event = await asyncio.wait_for(client.queue.get(), timeout=min(KEEPALIVE_S, left))
                    except TimeoutError:
                        if await request.is_disconnected():
                            break
                        yield ": keep-alive\n\n"
                        continue
                    if event is None:  # dropped: too far behind
                        break
                    yield sse(event)
            finally:
                hub.disconnect(client)

        return StreamingResponse(
            stream(), media_type="text/event-stream", headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"}
        )

    return app
