"""`SpecScorer`: the one way a semantic reward is computed on the client side, by the trainer, evaluation, the
prompt lab and `linguafluid.client`'s wrappers alike.

A spec is registered once; each batch of states is described locally with the spec's template (the same code the
service runs), and only the states whose sentences the exact sentence cache does not hold yet go to the service's
spec route (`POST /v1/specs/{id}/rewards`: the service describes them again and scores them), one state per
distinct sentence. The cache is exact: a sentence's reward is fixed once the service has scored it, and the scorer
checks each sentence the service sends back against its own, turning the cache off (with a warning) if they ever
differ. The transform is the spec's, applied by the service: a new transform is one change, in
`linguafluid.spec.transforms`.

The scorer speaks to the service through anything with `registered`, `spec` and `score` (a
`linguafluid.client.RewardClient`), so this package needs no HTTP.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from linguafluid.spec.reward_spec import RewardSpec
from linguafluid.spec.templates import StateTemplate
from linguafluid.spec.weighted import AnySpec, PartsTemplate, WeightedSpec, describer, load_spec

log = logging.getLogger("linguafluid.spec")

SpecLike = RewardSpec | WeightedSpec | Mapping[str, Any] | str | Path
MAX_INFO_ITEMS = 4096  # a numeric info value longer than this is not sent (a field, not a scalar a template reads)
NOT_STATE = frozenset({"terminal_observation", "final_obs", "final_info", "episode", "TimeLimit.truncated"})
CACHE_ENTRIES = 500_000  # sentences kept; beyond, the oldest go (a few hundred bytes each)


def as_spec(spec: SpecLike) -> AnySpec:
    """A spec (plain or weighted) from a spec, a mapping (a spec or a config's reward part) or the path of a
    YAML/JSON file."""
    if isinstance(spec, RewardSpec | WeightedSpec):
        return spec
    return load_spec(spec)


def is_spec_id(spec: object) -> bool:
    """Whether `spec` names a registered spec by its id rather than giving one (a file path ends in .yaml/.json)."""
    return isinstance(spec, str) and spec.startswith("rs-") and not spec.endswith((".yaml", ".yml", ".json"))


def reached_state(observation: Any, ended: bool, final_observation: Any | None) -> np.ndarray:
    """The state a step reached: the episode's last observation where the step ended it (a vector env's observation
    is then already the next episode's first), else the observation."""
    return np.asarray(final_observation if ended and final_observation is not None else observation)


def numeric_info(info: Mapping[str, Any]) -> dict[str, float | list[float]]:
    """The numbers in a step's info, as the spec routes take them (strings, objects, big arrays and the vector env's
    own bookkeeping are left out)."""
    numbers: dict[str, float | list[float]] = {}
    for key, value in info.items():
        if key.startswith("_") or key in NOT_STATE or isinstance(value, str | bytes):
            continue
        array = np.asarray(value)
        if array.dtype.kind not in "biuf" or array.size > MAX_INFO_ITEMS:
            continue
        numbers[str(key)] = float(array) if array.ndim == 0 else array.astype(np.float64).ravel().tolist()
    return numbers


class ScoredLike(Protocol):
    """What the service answers for a batch of states (`linguafluid.client.ScoredStates`)."""

    @property
    def rewards(self) -> np.ndarray: ...

    @property
    def sentences(self) -> list[str]: ...


class RecordLike(Protocol):
    """A registered spec as the service stored it (`linguafluid.proto.rest.SpecRecord`)."""

    @property
    def id(self) -> str: ...

    @property
    def spec(self) -> AnySpec: ...


class SpecService(Protocol):
    """What the scorer needs of the reward service (`linguafluid.client.RewardClient` is one)."""

    def registered(self, spec: SpecLike) -> RecordLike: ...

    def spec(self, spec_id: str) -> AnySpec: ...

    def score(
        self,
        spec_id: str,
        observations: Sequence[Sequence[float]] | np.ndarray,
        infos: Sequence[Mapping] | None = None,
        actions: Sequence[Any] | np.ndarray | None = None,
    ) -> ScoredLike: ...

    def close(self) -> None: ...


class SpecScorer:
    """Scores batches of states with one registered spec, through the exact sentence cache where it applies.

    `spec`: a `RewardSpec` or `WeightedSpec`, a mapping or a file (registered on construction), or the id of a
    registered spec. A weighted spec is scored by the service as the weighted sum of its parts; its sentence, the
    parts' joined, fixes that sum, so the cache holds for it as for a plain spec.
    """

    def __init__(self, spec: SpecLike, service: SpecService, *, cache: bool = True) -> None:
        self.service = service
        if is_spec_id(spec):
            self.spec_id = str(spec)
            self.spec = service.spec(self.spec_id)
        else:
            record = service.registered(as_spec(spec))  # the spec as stored: the model that scores it filled in
            self.spec, self.spec_id = record.spec, record.id
        self.template: StateTemplate | PartsTemplate = describer(self.spec)
        self.cache: dict[str, float] | None = {} if cache else None
        self.requests = 0  # requests sent to the service
        self.states = 0  # states scored
        self.sent = 0  # of them, sent to the service (the rest came from the cache)

    @property
    def cache_hit_rate(self) -> float | None:
        """The share of the states scored so far whose reward came from the sentence cache; None before any."""
        return 1.0 - self.sent / self.states if self.states else None

    def describe(
        self,
        observations: Sequence[Any] | np.ndarray,
        infos: Sequence[Mapping[str, Any]],
        actions: Sequence[Any] | np.ndarray | None = None,
    ) -> list[str]:
        """The spec's sentence of each state, written here (what the service writes too); `actions`: the one that
        reached each state, where the template reads it."""
        return self.template.describe_many(np.asarray(observations), infos, actions)

    def score(
        self,
        observations: Sequence[Any] | np.ndarray,
        infos: Sequence[Mapping[str, Any]],
        sentences: list[str] | None = None,
        actions: Sequence[Any] | np.ndarray | None = None,
    ) -> tuple[np.ndarray, list[str]]:
        """(rewards, sentences) of a batch of states, in one request for the distinct sentences the cache does not
        hold (`sentences`: the states' own, where the caller has described them already)."""
        local = sentences if sentences is not None else self.describe(observations, infos, actions)
        self.states += len(local)
        if self.cache is None:
            scored = self._send(observations, infos, actions, range(len(local)))
            return scored.rewards, scored.sentences
        first: dict[str, int] = {}  # each sentence the cache lacks, at its first row
        for i, sentence in enumerate(local):
            if sentence not in self.cache:
                first.setdefault(sentence, i)
        todo = list(first.values())
        if todo:
            scored = self._send(observations, infos, actions, todo)
            for i, sentence, reward in zip(todo, scored.sentences, scored.rewards, strict=True):
                if sentence != local[i]:
                    log.warning("the service describes a state as %r, this client as %r: cache off", sentence, local[i])
                    self.cache = None
                    self.states -= len(local)
                    return self.score(observations, infos, actions=actions)
                self._keep(sentence, float(reward))
        cache = self.cache
        return np.array([cache[s] for s in local], dtype=np.float64), local

    def _send(
        self,
        observations: Sequence[Any] | np.ndarray,
        infos: Sequence[Mapping[str, Any]],
        actions: Sequence[Any] | np.ndarray | None,
        rows: Any,
    ) -> Any:
        rows = list(rows)
        sent_infos = [numeric_info(infos[i]) for i in rows] if self.template.reads_info else None
        sent_actions = (
            np.array([np.asarray(actions[i], dtype=np.float64).ravel() for i in rows])
            if self.template.reads_action and actions is not None
            else None
        )
        scored = self.service.score(
            self.spec_id, np.array([np.asarray(observations[i]).ravel() for i in rows]), sent_infos, sent_actions
        )
        self.requests += 1
        self.sent += len(rows)
        return scored

    def _keep(self, sentence: str, reward: float) -> None:
        assert self.cache is not None
        if len(self.cache) >= CACHE_ENTRIES:
            del self.cache[next(iter(self.cache))]
        self.cache[sentence] = reward
