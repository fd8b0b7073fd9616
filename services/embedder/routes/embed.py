"""`POST /embed` (native) and `POST /v1/embeddings` (OpenAI-compatible, so standard clients work unchanged)."""

from __future__ import annotations

import asyncio
import base64

import numpy as np
from fastapi import APIRouter, Request, Response
from linguafluid.embedder.callers import client_of
from linguafluid.embedder.deps import ERROR_RESPONSES, get_runtime, get_state
from linguafluid.embedder.errors import ApiError
from linguafluid.embedder.scoring import check_texts, embed_texts
from linguafluid.proto.rest import (
    EmbedRequest,
    EmbedResponse,
    OpenAIEmbedding,
    OpenAIEmbeddingsRequest,
    OpenAIEmbeddingsResponse,
    OpenAIUsage,
)

router = APIRouter()


@router.post("/embed", response_model=EmbedResponse, responses=ERROR_RESPONSES)
async def embed(body: EmbedRequest, request: Request) -> Response:
    state = get_state(request)
    runtime = get_runtime(state, body.model)
    check_texts(state.settings, body.texts, "texts")
    vectors, _ = await embed_texts(runtime, body.texts, client_of(request))
    answer = EmbedResponse.model_construct(model=runtime.name, dim=runtime.dim, embeddings=vectors.tolist())
    return Response(answer.model_dump_json(), media_type="application/json")


def shorten(vectors: np.ndarray, dimensions: int) -> np.ndarray:
    """OpenAI's `dimensions`: the first components, scaled back to unit length (cosines stay cosines)."""
    head = np.asarray(vectors, dtype=np.float32)[:, :dimensions]
    norms = np.linalg.norm(head, axis=1, keepdims=True)
    return head / np.where(norms > 0, norms, 1.0)


@router.post("/v1/embeddings", response_model=OpenAIEmbeddingsResponse, responses=ERROR_RESPONSES)
async def openai_embeddings(body: OpenAIEmbeddingsRequest, request: Request) -> Response:
    state = get_state(request)
    runtime = get_runtime(state, body.model)
    texts = [body.input] if isinstance(body.input, str) else body.input
    if not texts:
        raise ApiError(422, "invalid_request", "input: at least one text is required")
    check_texts(state.settings, texts, "input")
    if body.dimensions is not None and body.dimensions > runtime.dim:
        raise ApiError(
            422,
            "invalid_request",
            f"dimensions: at most {runtime.dim} for model {runtime.name}",
        )
    vectors, _ = await embed_texts(runtime, texts, client_of(request))
    if body.dimensions is not None and body.dimensions < runtime.dim:
        vectors = shorten(vectors, body.dimensions)
    # The tokenizer is not safe to share across threads: count tokens on the encoder thread.
    loop = asyncio.get_running_loop()
    tokens = await loop.run_in_executor(state.executor, runtime.encoder.count_tokens, texts)
    if body.encoding_format == "base64":
        data = [
            OpenAIEmbedding.model_construct(
                index=i, embedding=base64.b64encode(v.astype("<f4").tobytes()).decode(), object="embedding"
            )
            for i, v in enumerate(vectors)
        ]
    else:
        data = [
            OpenAIEmbedding.model_construct(index=i, embedding=v, object="embedding")
            for i, v in enumerate(np.asarray(vectors).tolist())
        ]
    answer = OpenAIEmbeddingsResponse.model_construct(
        object="list",
        data=data,
        model=runtime.name,
        usage=OpenAIUsage(prompt_tokens=tokens, total_tokens=tokens),
    )
    return Response(answer.model_dump_json(), media_type="application/json")
