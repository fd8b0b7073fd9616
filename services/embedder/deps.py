"""Request-level checks shared by the routes: model lookup, text limits (the API key is checked before them, by
`middleware.ApiKeyCheck`)."""

from __future__ import annotations

import logging
from collections.abc import Awaitable, Callable
from typing import Any, TypeVar

import numpy as np
from fastapi import Request
from fastapi.exceptions import RequestValidationError
from linguafluid.embedder.batching import QueueFullError
from linguafluid.embedder.errors import ApiError
from linguafluid.embedder.runtime import ModelRuntime
from linguafluid.embedder.state import EmbedderState
from linguafluid.proto.rest import ErrorResponse
from linguafluid.spec import RewardTransform, TransformError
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


def check_texts(state: EmbedderState, texts: list[str], field: str) -> None:
    settings = state.settings
    if len(texts) > settings.max_texts:
        raise ApiError(413, "payload_too_large", f"{field}: {len(texts)} texts, limit {settings.max_texts}")
    for index, text in enumerate(texts):
        if not text.strip():
            raise ApiError(422, "invalid_request", f"{field}[{index}]: empty text")
        if not text.isascii() and not _is_unicode(text):
            raise ApiError(
                422, "invalid_request", f"{field}[{index}]: not valid Unicode (a lone surrogate such as \\ud800)"
            )
        if len(text) > settings.max_chars:
            raise ApiError(
                422,
                "invalid_request",
                f"{field}[{index}]: {len(text)} characters, limit {settings.max_chars}",
            )


def _is_unicode(text: str) -> bool:
    """Whether a text encodes as UTF-8: JSON's \\ud800 escapes decode to lone surrogates, which no tokenizer takes."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


async def embed_texts(runtime: ModelRuntime, texts: list[str], client: str) -> tuple[np.ndarray, list[bool]]:
    """`runtime.embed` for `client`, with overload and encoder failures turned into honest HTTP errors."""
    try:
        return await runtime.embed(texts, client)
    except QueueFullError as error:
        raise ApiError(429, "overloaded", str(error), headers={"Retry-After": "1"}) from error
    except Exception as error:
        log.exception("encoder failure on model %s", runtime.name)
        raise ApiError(503, "encoder_failed", f"model {runtime.name} failed: {type(error).__name__}") from error


async def transform_rewards(
    runtime: ModelRuntime, goal: str, sentences: list[str], transform: RewardTransform, client: str
) -> tuple[np.ndarray, list[bool]]:
    """The transform's reward of each sentence, and whether its vector came from a cache. One pass embeds the
    goal, the transform's anchors and each distinct sentence once (their vectors are cached like any text)."""
    distinct = list(dict.fromkeys(sentences))
    head = 1 + len(transform.anchors)
    vectors, cached = await embed_texts(runtime, [goal, *transform.anchors, *distinct], client)
    try:
        scores = transform.apply(vectors[0], vectors[1:head], vectors[head:])
    except TransformError as error:
        raise ApiError(422, "invalid_request", f"transform: {error}") from error
    row = {sentence: i for i, sentence in enumerate(distinct)}
    rows = [row[sentence] for sentence in sentences]
    return scores[rows], [cached[head + i] for i in rows]
