"""REST contract of the embedder service (`linguafluid.embedder`).

These pydantic models are the single definition of the HTTP API: the service validates requests with them and
clients (the trainer, other projects) build requests from them. Strict strings on purpose: a number where a text is
expected is a client bug, reported as 422, never silently stringified.
"""

from __future__ import annotations

from typing import Literal

from linguafluid.spec import TransformSpec
from linguafluid.spec.weighted import SpecBody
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
    """A registered spec, plain or weighted, and its id (a content hash of the canonical spec)."""

    id: str
    spec: SpecBody


class SpecListResponse(BaseModel):
    """One page of the registered specs, by id; `next`: the `after` of the next page (null on the last one)."""

    specs: list[SpecRecord]
    next: str | None = None


class SpecRewardsRequest(_Request):
    """Raw states in: one observation per state (a flat list of numbers) and, where the template reads them, infos
    and the actions that reached the states."""

    observations: list[list[Number]] = Field(min_length=1)
    infos: list[Info] | None = Field(default=None, description="one per observation, where given")
    actions: list[list[Number]] | None = Field(
        default=None,
        description="one per observation, where the template reads `action`: the action passed to the step that "
        "reached the state, flat (a Discrete action is [a])",
    )


class SpecRewardsResponse(BaseModel):
    id: str
    model: str
    precision: str
    rewards: list[float]
    sentences: list[str]


class SpecCheckRequest(SpecRewardsRequest):
    """Sample states with the client's own physical rewards; which sample is the rest state and which the goal."""

    physical_rewards: list[Number] = Field(min_length=1)
    rest_index: int | None = Field(
        default=None,
        ge=0,
        description="the sample where the system settles with zero action (what a bad reward may prefer to the "
        "goal); leave it out for a task with no such state",
    )
    goal_index: int | None = Field(
        default=None, ge=0, description="the goal state's sample; leave it out where no sample is the goal"
    )
    termination: Literal["failure", "success"] | None = Field(
        default=None,
        description="how the env ends an episode before its time limit, where it does: on failure (CartPole) the "
        "reward must not be negative, on success (MountainCar) it must not be positive before success",
    )
    terminal: list[bool] | None = Field(
        default=None, description="one per observation: the samples that ended an episode (success states)"
    )


class SpecCheckResponse(SpecRewardsResponse):
    kendall_tau: float | None = Field(description="null where either reward is constant")
    spearman_rho: float | None
    spread: float = Field(description="standard deviation of the semantic reward over the samples")
    rest_share: float | None = Field(description="share of the samples scoring below the rest state")
    rest_physical_share: float | None = Field(description="the same share by the physical reward")
    goal_excess: float | None = Field(description="how far the best sample scores above the goal, share of range")
    termination: Literal["failure", "success"] | None = Field(description="as the request gave it")
    suggested_shift: float = Field(
        description="the transform shift that passes the termination check (0: none needed), 1% of range to spare"
    )
    verdict: str = Field(description="ok, or trapped / misaimed / flat / weak / quits / stalls joined by +")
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


# --- proposals (`/v1/proposals`) ------------------------------------------------------------------------------


class QuantityRequest(_Request):
    """A named number of a state (an expression over `obs`/`info`/`action` in the template grammar) and, optionally, the
    value it should reach."""

    name: StrictStr = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]{0,63}$")
    expression: StrictStr = Field(min_length=1, max_length=400)
    target: Number | None = None


class ProposalRequest(SpecRewardsRequest):
    """Sample states with the client's own (proxy) rewards, a goal and quantities: candidate specs come back,
    judged on the samples and ranked (`linguafluid.spec.proposals`)."""

    goal: StrictStr = Field(min_length=1, max_length=2000)
    quantities: list[QuantityRequest] = Field(
        default_factory=list, max_length=4, description="empty: obs[i] of each observation component, at most 6"
    )
    physical_rewards: list[Number] = Field(min_length=2)
    termination: Literal["failure", "success"] | None = Field(
        default=None, description="how the env ends an episode before its time limit, where it does"
    )
    terminal: list[bool] | None = Field(default=None, description="one per observation: the samples that ended one")
    model: StrictStr | None = None


class ProposalRecord(BaseModel):
    rank: int = Field(description="1 = best: ok verdicts first, then fewer failed checks, then Kendall tau-a")
    name: str
    id: str = Field(description="the spec's id: POST /v1/specs with `spec` registers it under this id")
    spec: SpecBody
    verdict: str
    reasons: list[str]
    kendall_tau: float | None
    kendall_tau_a: float | None = Field(description="ties count against: the ranking's key")
    spearman_rho: float | None
    spread: float
    distinct_sentences: int
    unexplained_by_words: float = Field(description="share of the proxy's variance within states that share a sentence")
    unexplained_by_parts: float | None = Field(
        default=None, description="a weighted candidate's: 1 - R^2 of the proxy's fit on its parts' rewards"
    )
    kind: Literal["words", "numbers", "part", "weighted", "equal"] = Field(
        default="words",
        description="what it reads: every quantity's words in one sentence, their plain numbers, one quantity's "
        "words alone, or parts summed with fitted weights or with equal ones",
    )


class ProposalResponse(BaseModel):
    model: str
    precision: str
    termination: Literal["failure", "success"] | None
    unexplained_by_quantities: float = Field(
        description="1 - R^2 of a least-squares fit of the proxy on each quantity and its square"
    )
    distinct_sentences: int = Field(default=0, description="over every candidate: the sentences embedded, each once")
    proposals: list[ProposalRecord]
