"""`RewardClient`: the embedder's HTTP API from Python, with the retries and chunking a training loop needs.

Requests go through `linguafluid.client.replicas` (retries with back-off, failover between replicas, clear errors
when the budget runs out). A reward is never made up: no zero stands in for an answer that did not come. Specs live
in each replica's own folder; their ids are content hashes, so a spec this client registered and a replica does
not know is registered there again from the content the client holds, under the same id, and the request is sent
again.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from linguafluid.client.replicas import (
    Replicas,
    RewardRequestError,
    replica_urls,
)
from linguafluid.proto.rest import (
    EmbedRequest,
    EmbedResponse,
    ProposalRequest,
    ProposalResponse,
    QuantityRequest,
    RewardRequest,
    RewardResponse,
    SpecCheckRequest,
    SpecCheckResponse,
    SpecListResponse,
    SpecRecord,
    SpecRewardsRequest,
    SpecRewardsResponse,
)
from linguafluid.settings import read_secret
from linguafluid.spec import TransformSpec
from linguafluid.spec.scorer import SpecLike, as_spec, numeric_info
from linguafluid.spec.weighted import AnySpec

log = logging.getLogger("linguafluid.client")

__all__ = ["RewardClient", "ScoredStates", "SpecLike", "as_spec"]

MAX_TEXTS_PER_REQUEST = 1024  # the embedder's default LF_EMBEDDER_MAX_TEXTS


@dataclass(frozen=True)
class ScoredStates:
    """What a spec made of a batch of states: one reward and one sentence per state."""

    rewards: np.ndarray  # float64, one per observation
    sentences: list[str]
    model: str
    precision: str


class RewardClient:
    """Sync client of the embedder: `/reward`, `/embed` and the reward-spec routes under `/v1/specs`.

    `url` defaults to $LF_EMBEDDER_URL, then http://127.0.0.1:8100; several replicas may be given (a list, or
    commas between them), and the client fails over between them. `api_key` defaults to $LF_EMBEDDER_API_KEY.
    Batches larger than the service takes in one request (`max_texts`) are split and joined back in order.
    """

    def __init__(
        self,
        url: str | Sequence[str] | None = None,
        *,
        model: str | None = None,
        api_key: str | None = None,
        timeout_s: float = 30.0,
        retry_for_s: float = 60.0,
        max_texts: int = MAX_TEXTS_PER_REQUEST,
    ) -> None:
        api_key = api_key if api_key is not None else read_secret("LF_EMBEDDER_API_KEY")
        self._transport = Replicas(
            replica_urls(url),
            api_key=api_key,
            timeout_s=timeout_s,
            retry_for_s=retry_for_s,
            on_unknown_spec=self._register_again,
        )
        self.model = model
        self.max_texts = max_texts
        self._held: dict[str, AnySpec] = {}  # specs registered by this client, by id, as the service stored them
        self.served_model: str | None = None  # the model the embedder answered with
        self.precision: str | None = None  # and the precision it ran at
        self.calls = 0
        self.descriptions = 0
        self.cached = 0

    @property
    def urls(self) -> list[str]:
        """Every replica's URL, in order."""
        return self._transport.urls

    @property
    def url(self) -> str:
        """The replica requests go to now."""
        return self._transport.url

    @property
    def timeout_s(self) -> float:
        """How long one request may take to be answered."""
        return self._transport.timeout_s

    @property
    def retry_for_s(self) -> float:
        """How long a request is retried before the embedder counts as unavailable."""
        return self._transport.retry_for_s

    @property
    def failovers(self) -> int:
        """Requests moved to another replica so far."""
        return self._transport.failovers

    @property
    def cache_hit_rate(self) -> float | None:
        """The share of the descriptions sent so far that the embedder answered from its cache; None before any."""
        return self.cached / self.descriptions if self.descriptions else None

    def __enter__(self) -> RewardClient:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    def close(self) -> None:
        self._transport.close()

    # --- cosines and embeddings ---------------------------------------------------------------------------------

    def rewards(
        self, goal: str, descriptions: Sequence[str], *, transform: TransformSpec | Mapping[str, Any] | None = None
    ) -> np.ndarray:
        """The reward of each description for `goal` (cosine, or `transform` of cosines), one request per chunk."""
        transform = TransformSpec.model_validate(transform) if isinstance(transform, Mapping) else transform
        parts = []
        for start in range(0, len(descriptions), self.max_texts):
            chunk = list(descriptions[start : start + self.max_texts])
            body = RewardRequest(goal=goal, descriptions=chunk, model=self.model, transform=transform)
            answer = RewardResponse.model_validate_json(self._post("/reward", body.model_dump(exclude_none=True)))
            parts.append(self._checked(answer.rewards, len(chunk), answer.model, answer.precision))
            self.cached += sum(answer.cached)
        return np.concatenate(parts) if parts else np.zeros(0)

    def embed(self, texts: Sequence[str]) -> np.ndarray:
        """Unit embeddings (float32, one row per text) from `/embed`."""
        parts = []
        for start in range(0, len(texts), self.max_texts):
            chunk = list(texts[start : start + self.max_texts])
            body = EmbedRequest(texts=chunk, model=self.model).model_dump(exclude_none=True)
            answer = EmbedResponse.model_validate_json(self._post("/embed", body))
            self.served_model = answer.model
            vectors = np.asarray(answer.embeddings, dtype=np.float32)
            if vectors.shape[0] != len(chunk):
                raise RewardRequestError(f"embedder answered {vectors.shape[0]} embeddings for {len(chunk)} texts")
            parts.append(vectors)
        return np.concatenate(parts) if parts else np.zeros((0, 0), dtype=np.float32)

    # --- reward specs -------------------------------------------------------------------------------------------

    def register(self, spec: SpecLike) -> str:
        """Register a spec (idempotent: the same spec always gets the same id) and return its id."""
        return self.registered(spec).id

    def registered(self, spec: SpecLike) -> SpecRecord:
        """Register a spec and return the service's record of it: the id and the spec as stored (with the serving
        model filled in)."""
        body = as_spec(spec).model_dump(exclude_none=True)
        record = SpecRecord.model_validate_json(self._post("/v1/specs", body, ok=(200, 201)))
        self._held[record.id] = record.spec
        return record

    def spec(self, spec_id: str) -> AnySpec:
        return SpecRecord.model_validate_json(self._get(f"/v1/specs/{spec_id}")).spec

    def specs(self) -> dict[str, AnySpec]:
        """The specs this client registered, by id (the pages of GET /v1/specs, followed to the last)."""
        found: dict[str, AnySpec] = {}
        page = SpecListResponse.model_validate_json(self._get("/v1/specs"))
        while True:
            found.update({record.id: record.spec for record in page.specs})
            if page.next is None:
                return found
            page = SpecListResponse.model_validate_json(self._get(f"/v1/specs?after={page.next}"))

    def score(
        self,
        spec_id: str,
        observations: Sequence[Sequence[float]] | np.ndarray,
        infos: Sequence[Mapping] | None = None,
        actions: Sequence[Any] | np.ndarray | None = None,
    ) -> ScoredStates:
        """Rewards and sentences of a batch of raw observations (and infos and the actions that reached them, where
        the template reads them)."""
        observations = _rows(observations)
        action_rows = _rows(actions) if actions is not None else None
        rewards, sentences = [], []
        model = precision = ""
        for start in range(0, len(observations), self.max_texts):
            stop = start + self.max_texts
            body = SpecRewardsRequest(
                observations=observations[start:stop],
                infos=[dict(info) for info in infos[start:stop]] if infos is not None else None,
                actions=action_rows[start:stop] if action_rows is not None else None,
            )
            answer = SpecRewardsResponse.model_validate_json(
                self._post(f"/v1/specs/{spec_id}/rewards", body.model_dump(exclude_none=True))
            )
            rewards.append(self._checked(answer.rewards, len(body.observations), answer.model, answer.precision))
            sentences += answer.sentences
            model, precision = answer.model, answer.precision
        return ScoredStates(np.concatenate(rewards) if rewards else np.zeros(0), sentences, model, precision)

    def check(
        self,
        spec_id: str,
        observations: Sequence[Sequence[float]] | np.ndarray,
        physical_rewards: Sequence[float] | np.ndarray,
        *,
        infos: Sequence[Mapping] | None = None,
        actions: Sequence[Any] | np.ndarray | None = None,
        rest_index: int | None = None,
        goal_index: int | None = None,
        termination: Literal["failure", "success"] | None = None,
        terminal: Sequence[bool] | None = None,
    ) -> SpecCheckResponse:
        """Judge a spec on sample states against their physical rewards: tau, rho, the lab's checks, a verdict
        (`termination`: "failure" or "success" where the env ends episodes early; `terminal`: which samples did)."""
        body = SpecCheckRequest(
            observations=_rows(observations),
            infos=[dict(info) for info in infos] if infos is not None else None,
            actions=_rows(actions) if actions is not None else None,
            physical_rewards=[float(r) for r in physical_rewards],
            rest_index=rest_index,
            goal_index=goal_index,
            termination=termination,
            terminal=[bool(t) for t in terminal] if terminal is not None else None,
        )
        return SpecCheckResponse.model_validate_json(
            self._post(f"/v1/specs/{spec_id}/check", body.model_dump(exclude_none=True))
        )

    def propose(
        self,
        goal: str,
        quantities: Sequence[Any],
        observations: Sequence[Sequence[float]] | np.ndarray,
        physical_rewards: Sequence[float] | np.ndarray,
        *,
        infos: Sequence[Mapping] | None = None,
        actions: Sequence[Any] | np.ndarray | None = None,
        termination: Literal["failure", "success"] | None = None,
        terminal: Sequence[bool] | None = None,
        model: str | None = None,
    ) -> ProposalResponse:
        """Candidate specs for `goal` from `quantities` (each with `name`, `expression` and `target`; none: obs[i] of
        each component), judged on sample states against their proxy rewards and ranked, by the service
        (`POST /v1/proposals`): nothing is registered."""
        body = ProposalRequest(
            goal=goal,
            quantities=[QuantityRequest(name=q.name, expression=q.expression, target=q.target) for q in quantities],
            observations=_rows(observations),
            infos=[numeric_info(info) for info in infos] if infos is not None else None,
            actions=_rows(actions) if actions is not None else None,
            physical_rewards=[float(r) for r in physical_rewards],
            termination=termination,
            terminal=[bool(t) for t in terminal] if terminal is not None else None,
            model=model or self.model,
        )
        return ProposalResponse.model_validate_json(self._post("/v1/proposals", body.model_dump(exclude_none=True)))

    # --- transport ----------------------------------------------------------------------------------------------

    def _checked(self, values: list[float], expected: int, model: str, precision: str) -> np.ndarray:
        rewards = np.asarray(values, dtype=np.float64)
        if rewards.shape != (expected,) or not np.all(np.isfinite(rewards)):
            raise RewardRequestError(f"embedder answered {rewards.shape} rewards for {expected} states")
        self.served_model, self.precision = model, precision
        self.calls += 1
        self.descriptions += expected
        return rewards

    def _get(self, path: str) -> bytes:
        return self._request("GET", path, None, (200,))

    def _post(self, path: str, body: dict[str, Any], ok: tuple[int, ...] = (200,)) -> bytes:
        return self._request("POST", path, body, ok)

    def _request(self, method: str, path: str, body: dict[str, Any] | None, ok: tuple[int, ...]) -> bytes:
        return self._transport.request(method, path, body, ok)

    def _register_again(self, spec_id: str) -> bool:
        """A replica did not know spec `spec_id`: whether this client holds it and registered it there again (under
        the same id: ids are content hashes), so that the request can be sent again."""
        if spec_id not in self._held:
            return False
        log.info("embedder at %s does not know spec %s; registering it there again", self.url, spec_id)
        body = self._held[spec_id].model_dump(exclude_none=True)
        record = SpecRecord.model_validate_json(self._post("/v1/specs", body, ok=(200, 201)))
        if record.id != spec_id:
            raise RewardRequestError(
                f"embedder at {self.url} registers spec {spec_id} as {record.id}: the replicas differ (their "
                "models or versions), so their rewards would too"
            )
        return True


def _rows(states: Sequence[Any] | np.ndarray) -> list[list[float]]:
    """Observations or actions as JSON-ready rows: each flattened to a list of floats (a Discrete action becomes
    [a]; NaN stays NaN: the service refuses it)."""
    return [np.asarray(row, dtype=np.float64).ravel().tolist() for row in states]
