"""A weighted reward spec: the sum of parts, each a whole reward spec with its own goal, template and transform.

    {parts: [{weight, spec: {goal, template, transform, model}}, ...]}

reward(s) = sum_i weight_i * reward_i(s), summed in float64 in the parts' canonical order, so that the service,
the client and a caller adding the parts' own rewards get the same number bit for bit. Where one quantity matters
more than another (a flow's energy against the actuators' effort), a weight says so, which words alone cannot.

The parts are kept in canonical order (by their own spec ids), so the same sum written in another order is the
same spec with the same id; its id hashes the canonical form (`rs-`, like a plain spec's: the routes, the
registry and the clients take either). Every part is scored by one model.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import yaml
from linguafluid.spec.reward_spec import RewardSpec, spec_id_of
from linguafluid.spec.templates import StateTemplate
from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    StrictFloat,
    Tag,
    TypeAdapter,
    field_validator,
    model_validator,
)

MAX_PARTS = 4  # as many as a proposal has quantities
PART_SEPARATOR = " | "  # between the parts' sentences, in the sentence the service returns for a state


class SpecPart(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    weight: StrictFloat = Field(description="the part's weight; a negative one charges for what the part rewards")
    spec: RewardSpec

    @field_validator("weight")
    @classmethod
    def _nonzero(cls, weight: float) -> float:
        if weight == 0:
            raise ValueError("a part of weight 0 adds nothing: leave it out")
        return weight


class WeightedSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")

    parts: list[SpecPart] = Field(min_length=2, max_length=MAX_PARTS)

    @model_validator(mode="after")
    def _canonical_and_one_model(self) -> WeightedSpec:
        ids = [part.spec.id for part in self.parts]
        if len(set(ids)) != len(ids):
            raise ValueError("parts: a spec appears twice; give it once, with the sum of its weights")
        models = {part.spec.model for part in self.parts}
        if len(models) > 1:
            raise ValueError(f"parts: one model scores every part; these name {sorted(map(str, models))}")
        self.parts.sort(key=lambda part: part.spec.id)
        return self

    @property
    def model(self) -> str | None:
        return self.parts[0].spec.model

    @property
    def goals(self) -> list[str]:
        """The parts' goal sentences, each once."""
        return list(dict.fromkeys(part.spec.goal for part in self.parts))

    def canonical(self) -> dict[str, Any]:
        return {"parts": [{"weight": part.weight, "spec": part.spec.canonical()} for part in self.parts]}

    @property
    def id(self) -> str:
        return spec_id_of(self.canonical())

    def build(self) -> PartsTemplate:
        return PartsTemplate([part.spec.template.build() for part in self.parts])


AnySpec = RewardSpec | WeightedSpec


def _kind(value: Any) -> str:
    parts = value.get("parts") if isinstance(value, Mapping) else getattr(value, "parts", None)
    return "weighted" if parts is not None else "plain"


# A request body or stored spec, told apart by its `parts` key (so that an error names the fields of the kind given)
SpecBody = Annotated[
    Annotated[RewardSpec, Tag("plain")] | Annotated[WeightedSpec, Tag("weighted")], Discriminator(_kind)
]
SPEC_BODY: TypeAdapter[AnySpec] = TypeAdapter(SpecBody)


def served_by(spec: AnySpec, model: str) -> AnySpec:
    """`spec` pinned to the model that scores it."""
    if isinstance(spec, WeightedSpec):
        parts = [part.model_copy(update={"spec": served_by(part.spec, model)}) for part in spec.parts]
        return WeightedSpec(parts=parts)
    return spec.model_copy(update={"model": model})


def shifted(spec: AnySpec, shift: float) -> AnySpec:
    """`spec` with `shift` added to its transform's, or to each part's (a weighted spec's sum then moves by `shift`
    times the sum of its weights)."""
    if isinstance(spec, WeightedSpec):
        parts = [part.model_copy(update={"spec": shifted(part.spec, shift)}) for part in spec.parts]
        return WeightedSpec(parts=parts)
    transform = spec.transform.model_copy(update={"shift": spec.transform.shift + shift})
    return spec.model_copy(update={"transform": transform})


def goals_of(spec: AnySpec) -> list[str]:
    """The goal sentences a spec scores against: its goal, or each part's, each once."""
    return spec.goals if isinstance(spec, WeightedSpec) else [spec.goal]


def shift_of(spec: AnySpec) -> float:
    """The constant a spec's transform adds to every reward (a weighted spec's: its parts' shifts, weighted)."""
    if isinstance(spec, WeightedSpec):
        return sum(part.weight * part.spec.transform.shift for part in spec.parts)
    return spec.transform.shift


def spec_text(spec: AnySpec) -> str:
    """A spec in a line: its goal and format, or each part's with its weight."""
    if isinstance(spec, WeightedSpec):
        return "; ".join(
            f'{part.weight:g} x (goal "{part.spec.goal}", format "{part.spec.template.format}")' for part in spec.parts
        )
    return f'goal "{spec.goal}"; format "{spec.template.format}"'


def describer(spec: AnySpec) -> StateTemplate | PartsTemplate:
    """What writes a state's sentence for `spec`: its template, or its parts' templates joined."""
    return spec.build() if isinstance(spec, WeightedSpec) else spec.template.build()


def weighted_sum(weights: Sequence[float], rewards: Sequence[Sequence[float] | np.ndarray]) -> np.ndarray:
    """sum_i weights[i] * rewards[i], in float64 and in this order: the one way a weighted spec's parts add up."""
    total = np.zeros(len(rewards[0]), dtype=np.float64)
    for weight, part in zip(weights, rewards, strict=True):
        total += weight * np.asarray(part, dtype=np.float64)
    return total


def weighted_from_config(config: Mapping[str, Any]) -> WeightedSpec:
    """A config's `reward_parts:` (each `{weight, goal?, template, reward_transform?}`; the config's `goal` and
    `embedder.model` where a part gives none), or a weighted spec itself."""
    if "parts" in config:
        return WeightedSpec.model_validate(dict(config))
    embedder = config.get("embedder") or {}
    model = embedder.get("model") if isinstance(embedder, Mapping) else None
    parts = []
    for part in config.get("reward_parts") or []:
        if not isinstance(part, Mapping):
            raise ValueError("reward_parts: each part is a mapping {weight, goal?, template, reward_transform?}")
        spec = {
            "goal": part["goal"] if part.get("goal") is not None else config.get("goal"),
            "template": part.get("template"),
            "transform": part.get("reward_transform") or {},
            "model": model,
        }
        parts.append({"weight": part.get("weight"), "spec": spec})
    return WeightedSpec.model_validate({"parts": parts})


def load_spec(config: Mapping[str, Any] | str | Path) -> AnySpec:
    """A spec, weighted or plain, from a mapping (a spec, or a config's reward part) or a YAML/JSON file."""
    if not isinstance(config, Mapping):
        raw = yaml.safe_load(Path(config).read_text())
        if not isinstance(raw, Mapping):
            raise ValueError(f"{config} must hold a mapping")
        config = raw
    if "parts" in config or "reward_parts" in config:
        return weighted_from_config(config)
    return RewardSpec.from_config(config)


class PartsTemplate:
    """A weighted spec's sentence of a state: each part's sentence, in the parts' order, joined by PART_SEPARATOR.
    It fixes every part's sentence, hence the weighted reward (what an exact sentence cache needs)."""

    def __init__(self, templates: Sequence[StateTemplate]) -> None:
        self.templates = list(templates)
        self.reads_info = any(template.reads_info for template in self.templates)
        self.reads_action = any(template.reads_action for template in self.templates)

    def describe(self, obs: Any, info: Mapping[str, Any], action: Any = None) -> str:
        return PART_SEPARATOR.join(template.describe(obs, info, action) for template in self.templates)

    def describe_many(
        self, observations: Any, infos: Sequence[Mapping[str, Any]] | None = None, actions: Any = None
    ) -> list[str]:
        described = [template.describe_many(observations, infos, actions) for template in self.templates]
        return [PART_SEPARATOR.join(sentences) for sentences in zip(*described, strict=True)]
