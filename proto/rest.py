"""REST contract of the embedder service (`linguafluid.embedder`).

These pydantic models are the single definition of the HTTP API: the service validates requests with them and
clients (the trainer, other projects) build requests from them. Strict strings on purpose: a number where a text is
expected is a client bug, reported as 422, never silently stringified.
"""

from __future__ import annotations

from typing import Literal

from linguafluid.spec import RewardSpec, TransformSpec
from pydantic import BaseModel, ConfigDict, Field, StrictFloat, StrictInt, StrictStr


class _Request(BaseModel):
    model_config = ConfigDict(extra="forbid")


class RewardRequest(_Request):
    """Score each description against the goal: reward i = cos(embed(goal), embed(descriptions[i])), or the
    `transform` of cosines (e.g. a contrast with an anti-goal sentence) in the same request."""

    goal: StrictStr
    descriptions: list[StrictStr] = Field(min_length=1)
    model: StrictStr | None = None
    transform: TransformSpec | None = None


class RewardResponse(BaseModel):
    model: str
    precision: str = Field(description="what computed the vectors: fp32 or bf16")
    rewards: list[float]
    cached: list[bool]


# --- reward specs (`/v1/specs`) -------------------------------------------------------------------------------

Number = StrictFloat | StrictInt  # a number, never a numeric string: "0.1" where 0.1 belongs is a client bug
Info = dict[StrictStr, Number | list[Number]]  # numbers only: what a template may read from a step's info


class SpecRecord(BaseModel):
    """A registered spec and its id (a content hash of the canonical spec)."""

    id: str
    spec: RewardSpec


class SpecListResponse(BaseModel):
    specs: list[SpecRecord]


class SpecRewardsRequest(_Request):
    """Raw states in: one observation per state (a flat list of numbers) and, where the template reads them, infos."""

    observations: list[list[Number]] = Field(min_length=1)
    infos: list[Info] | None = Field(default=None, description="one per observation, where given")


class SpecRewardsResponse(BaseModel):
    id: str
    model: str
    precision: str
    rewards: list[float]
    sentences: list[str]


class SpecCheckRequest(SpecRewardsRequest):
    """Sample states with the client's own physical rewards; which sample is the rest state and which the goal."""

    physical_rewards: list[Number] = Field(min_length=1)
    rest_index: int | None = Field(default=None, ge=0, description="the passive rest state's sample")
    goal_index: int | None = Field(default=None, ge=0, description="the goal state's sample")


class SpecCheckResponse(SpecRewardsResponse):
    kendall_tau: float | None = Field(description="null where either reward is constant")
    spearman_rho: float | None
    spread: float = Field(description="standard deviation of the semantic reward over the samples")
    rest_share: float | None = Field(description="share of the samples scoring below the rest state")
    rest_physical_share: float | None = Field(description="the same share by the physical reward")
    goal_excess: float | None = Field(description="how far the best sample scores above the goal, share of range")
    verdict: str = Field(description="ok, or trapped / misaimed / flat / weak joined by +")
    reasons: list[str]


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
