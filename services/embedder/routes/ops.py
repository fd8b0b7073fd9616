"""Operational endpoints: models, liveness, readiness, Prometheus metrics."""

from __future__ import annotations

from fastapi import APIRouter, Request, Response
from fastapi.responses import PlainTextResponse
from linguafluid.embedder.deps import get_state
from linguafluid.embedder.errors import error_response
from linguafluid.proto.rest import ErrorResponse, ModelInfo, ModelsResponse
from prometheus_client import CONTENT_TYPE_LATEST, generate_latest

router = APIRouter()


@router.get(
    "/models",
    response_model=ModelsResponse,
    responses={401: {"model": ErrorResponse}},
)
async def models(request: Request) -> ModelsResponse:
    state = get_state(request)
    return ModelsResponse(
        models=[
            ModelInfo(**runtime.encoder.info.model_dump(), default=runtime.name == state.default_model)
            for runtime in state.runtimes.values()
        ]
    )


@router.get("/health")
async def health() -> dict[str, str]:
    """The process is alive and serving HTTP (models may still be loading)."""
    return {"status": "ok"}


@router.get("/ready", response_model=None, responses={503: {"model": ErrorResponse, "description": "still loading"}})
async def ready(request: Request) -> Response | dict[str, object]:
    """Models loaded and warmed: the service answers /reward now. `store`: the disk store is `ok`, `off` (no cache
    dir) or `degraded` (its last read or write failed: vectors are served all the same, and `store_error` says why)."""
    state = get_state(request)
    if state.ready:
        answer: dict[str, object] = {"status": "ready", "models": list(state.runtimes)}
        if state.store is None:
            answer["store"] = "off"
        elif state.store_health.degraded:
            answer.update(store="degraded", store_error=state.store_health.last_error)
        else:
            answer["store"] = "ok"
        return answer
    if state.load_error:
        return error_response(503, "load_failed", state.load_error)
    return error_response(503, "not_ready", "models are still loading", headers={"Retry-After": "5"})


@router.get("/metrics", response_class=PlainTextResponse)
async def metrics(request: Request) -> Response:
    """Prometheus text exposition."""
    return Response(generate_latest(get_state(request).metrics.registry), media_type=CONTENT_TYPE_LATEST)
