"""The embedder's FastAPI app factory. Models load in the background at start-up, so `/health` answers at once
and `/ready` turns 200 once every configured model is loaded and warmed."""

from __future__ import annotations

import asyncio
import logging
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI
from linguafluid.embedder.callers import ClientIdentity
from linguafluid.embedder.errors import install_error_handlers
from linguafluid.embedder.middleware import ApiKeyCheck, BodySizeLimit, CancelOnDisconnect, RequestMetrics
from linguafluid.embedder.openapi import install_openapi
from linguafluid.embedder.routes import embed, ops, proposals, reward, specs
from linguafluid.embedder.settings import EmbedderSettings
from linguafluid.embedder.state import EmbedderState, EncoderFactory, load_sentence_encoder

log = logging.getLogger("linguafluid.embedder")


async def _load(state: EmbedderState) -> None:
    try:
        encoders = await asyncio.get_running_loop().run_in_executor(state.executor, state.load_encoders)
    except Exception as error:
        state.load_error = f"{type(error).__name__}: {error}"
        log.error("model loading failed: %s", state.load_error)
        return
    state.install(encoders)


def create_app(
    settings: EmbedderSettings | None = None, encoder_factory: EncoderFactory = load_sentence_encoder
) -> FastAPI:
    settings = settings or EmbedderSettings()
    state = EmbedderState(settings, encoder_factory)

    @asynccontextmanager
    async def lifespan(_: FastAPI) -> AsyncIterator[None]:
        loading = asyncio.create_task(_load(state), name="load-models")
        try:
            yield
        finally:
            await loading
            await state.close()

    app = FastAPI(
        title="LinguaFluid embedder",
        summary="Semantic rewards: cosine similarity of SBERT embeddings, served over HTTP",
        version="0.1.0",
        lifespan=lifespan,
        # FastAPI's /docs and /redoc pages load their scripts from a CDN: offline (and to a strict operator) they
        # are blank pages that reach outside. The schema itself is served, at /openapi.json.
        docs_url=None,
        redoc_url=None,
    )
    app.state.embedder = state
    install_error_handlers(app)
    install_openapi(app, settings)
    app.include_router(reward.router)
    app.include_router(embed.router)
    app.include_router(specs.router)
    app.include_router(proposals.router)
    app.include_router(ops.router)
    app.add_middleware(ClientIdentity)  # innermost: the routes and the micro-batcher see who is asking
    app.add_middleware(CancelOnDisconnect)  # a client that hangs up: its queued texts are not encoded
    app.add_middleware(BodySizeLimit, max_bytes=settings.max_body_bytes)
    app.add_middleware(ApiKeyCheck, api_keys=settings.api_keys())  # before the body limit: no key, no body read
    app.add_middleware(RequestMetrics, metrics=state.metrics)
    return app
