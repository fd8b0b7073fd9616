"""What the routes share to translate HTTP: the body parser, the error answers they document, the service state and
the model a request names (the API key is checked before them, by `middleware.ApiKeyCheck`). Scoring itself is
`linguafluid.embedder.scoring`, which never sees a request."""

from __future__ import annotations

import json
import logging
from collections.abc import Awaitable, Callable
from typing import Any, TypeVar

from fastapi import Request
from fastapi.exceptions import RequestValidationError
from linguafluid.embedder.errors import ApiError
from linguafluid.embedder.runtime import ModelRuntime
from linguafluid.embedder.state import EmbedderState
from linguafluid.proto.rest import ErrorResponse
from linguafluid.spec import RewardSpec
from linguafluid.spec.weighted import SPEC_BODY, AnySpec, WeightedSpec
from pydantic import BaseModel, ValidationError

log = logging.getLogger("linguafluid.embedder")

# OpenAPI documentation of the error answers the API endpoints can give.
ERROR_RESPONSES: dict[int | str, dict[str, object]] = {
    code: {"model": ErrorResponse} for code in (400, 401, 404, 413, 422, 429, 503)
}


Body = TypeVar("Body", bound=BaseModel)


def json_body(model: type[Body]) -> Callable[[Request], Awaitable[Body]]:
    """A route's body as `model`, parsed and validated by pydantic in one pass over the raw bytes. For the spec
    routes' bodies of numbers that is a third of the cost of FastAPI's json.loads, then validation. Errors are as
    FastAPI's: 400 for a body that is not JSON, 422 naming the field. Document it with `documented_body(model)`."""

    async def parse(request: Request) -> Body:
        try:
            return model.model_validate_json(await request.body())
        except ValidationError as error:
            raise RequestValidationError(error.errors(include_url=False)) from None

    return parse


async def spec_body(request: Request) -> AnySpec:
    """`POST /v1/specs`' body: a weighted spec where it has `parts`, else a plain one, each validated as itself so
    that an error names the field as the body gave it."""
    raw = await request.body()
    try:
        decoded = json.loads(raw)
    except ValueError:
        decoded = None  # pydantic says where the JSON breaks, below
    model: type[WeightedSpec] | type[RewardSpec] = (
        WeightedSpec if isinstance(decoded, dict) and "parts" in decoded else RewardSpec
    )
    try:
        return model.model_validate_json(raw)
    except ValidationError as error:
        raise RequestValidationError(error.errors(include_url=False)) from None


def documented_spec_body() -> dict[str, Any]:
    """`openapi_extra` for `POST /v1/specs`: a plain spec or a weighted one."""
    return {"requestBody": {"content": {"application/json": {"schema": SPEC_BODY.json_schema()}}, "required": True}}


def documented_body(model: type[BaseModel]) -> dict[str, Any]:
    """`openapi_extra` for a route whose body `json_body` parses: the request body's schema, as FastAPI writes it."""
    schema = {"content": {"application/json": {"schema": model.model_json_schema()}}, "required": True}
    return {"requestBody": schema}


def get_state(request: Request) -> EmbedderState:
    return request.app.state.embedder


def get_runtime(state: EmbedderState, model: str | None) -> ModelRuntime:
    """The loaded model a request names (or the default). Never loads anything: unknown names are 404."""
    if not state.ready:
        message = f"models failed to load: {state.load_error}" if state.load_error else "models are still loading"
        raise ApiError(503, "not_ready", message, headers={"Retry-After": "5"})
    name = model or state.default_model
    runtime = state.runtimes.get(name) if name else None
    if runtime is None:
        raise ApiError(404, "model_not_found", f"model {model!r} is not loaded; loaded: {', '.join(state.runtimes)}")
    return runtime
