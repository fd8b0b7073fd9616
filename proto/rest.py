"""REST contract of the embedder service (`linguafluid.embedder`).

These pydantic models are the single definition of the HTTP API: the service validates requests with them and
clients (the trainer, other projects) build requests from them. Strict strings on purpose: a number where a text is
expected is a client bug, reported as 422, never silently stringified.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, StrictStr


class _Request(BaseModel):
    model_config = ConfigDict(extra="forbid")


class RewardRequest(_Request):
    """Score each description against the goal: reward i = cos(embed(goal), embed(descriptions[i]))."""

    goal: StrictStr
    descriptions: list[StrictStr] = Field(min_length=1)
    model: StrictStr | None = None


class RewardResponse(BaseModel):
    model: str
    rewards: list[float]
    cached: list[bool]


class EmbedRequest(_Request):
    texts: list[StrictStr] = Field(min_length=1)
    model: StrictStr | None = None


class EmbedResponse(BaseModel):
    model: str
    dim: int
    embeddings: list[list[float]]


class OpenAIEmbeddingsRequest(BaseModel):
    """OpenAI's `POST /v1/embeddings` request. Token-id inputs are not supported (texts only)."""

    model_config = ConfigDict(extra="ignore")

    input: StrictStr | list[StrictStr]
    model: StrictStr | None = None
    encoding_format: Literal["float", "base64"] = "float"
    dimensions: int | None = Field(default=None, gt=0)
    user: str | None = None


class OpenAIEmbedding(BaseModel):
    object: Literal["embedding"] = "embedding"
    index: int
    embedding: list[float] | str


class OpenAIUsage(BaseModel):
    prompt_tokens: int
    total_tokens: int


class OpenAIEmbeddingsResponse(BaseModel):
    object: Literal["list"] = "list"
    data: list[OpenAIEmbedding]
    model: str
    usage: OpenAIUsage


class EncoderInfo(BaseModel):
    """What a loaded model is: its served name, where it came from, and how it runs."""

    model_config = ConfigDict(frozen=True)

    name: str
    source: str
    dim: int
    dtype: str
    device: str
    max_tokens: int


class ModelInfo(EncoderInfo):
    default: bool


class ModelsResponse(BaseModel):
    models: list[ModelInfo]


class ErrorDetail(BaseModel):
    type: str
    message: str


class ErrorResponse(BaseModel):
    """Every non-2xx answer of the embedder has this shape."""

    error: ErrorDetail
