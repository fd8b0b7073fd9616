"""A reward spec: everything that turns a state into the reward that trains, as one declarative, hashable object.

    {goal, template: {format, quantities, labels}, transform: {kind, baseline, best, worst, alpha}, model}

It is a config's reward part (`configs/<task>.yaml`: goal, template, reward_transform, embedder.model), the body of
the embedder's `POST /v1/specs`, and what `linguafluid.client.SemanticReward` takes. Its id is a content hash of
the canonical form, so the same reward has the same id wherever it is registered.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml
from linguafluid.spec.templates import LIMITS, StateTemplate, TemplateError
from linguafluid.spec.transforms import TransformSpec
from pydantic import BaseModel, ConfigDict, Field, StrictStr, field_validator, model_validator

MAX_SENTENCE_CHARS = 2000  # a goal or anchor sentence (the embedder's own text limit applies too)


def spec_id_of(canonical: Mapping[str, Any]) -> str:
    """`rs-` and 24 hex digits of the SHA-256 of a spec's canonical JSON (sorted keys, no spaces)."""
    text = json.dumps(canonical, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return "rs-" + hashlib.sha256(text.encode()).hexdigest()[:24]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class LabelSpec(_Strict):
    """A quantity cut into named bins: names[i] for edges[i-1] <= value < edges[i]."""

    of: StrictStr
    edges: list[float] = Field(max_length=LIMITS.names_per_label - 1)
    names: list[StrictStr] = Field(min_length=1, max_length=LIMITS.names_per_label)

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class TemplateSpec(_Strict):
    """State -> sentence (`linguafluid.spec.templates`): quantities over `obs`/`info`, labels, a format."""

    format: StrictStr = Field(min_length=1, max_length=LIMITS.format_chars)
    quantities: dict[StrictStr, StrictStr] = Field(max_length=LIMITS.quantities)
    labels: dict[StrictStr, LabelSpec] = Field(default_factory=dict, max_length=LIMITS.labels)

    @model_validator(mode="after")
    def _compiles(self) -> TemplateSpec:
        try:
            self.build()
        except TemplateError as error:
            raise ValueError(str(error)) from None
        return self

    def build(self) -> StateTemplate:
        return StateTemplate(self.format, self.quantities, {k: v.model_dump() for k, v in self.labels.items()})


class RewardSpec(_Strict):
    goal: StrictStr = Field(min_length=1, max_length=MAX_SENTENCE_CHARS)
    template: TemplateSpec
    transform: TransformSpec = Field(default_factory=TransformSpec)
    model: StrictStr | None = Field(default=None, min_length=1, description="served model name; default: the service's")

    @field_validator("transform")
    @classmethod
    def _anchors_fit(cls, transform: TransformSpec) -> TransformSpec:
        for anchor in (transform.best, transform.worst, transform.baseline):
            if anchor is not None and len(anchor) > MAX_SENTENCE_CHARS:
                raise ValueError(f"anchor sentences are limited to {MAX_SENTENCE_CHARS} characters")
        return transform

    def canonical(self) -> dict[str, Any]:
        """The form that is hashed: defaults filled, only the transform fields its kind reads, keys sorted."""
        return {
            "goal": self.goal,
            "template": self.template.model_dump(),
            "transform": self.transform.canonical(),
            "model": self.model,
        }

    @property
    def id(self) -> str:
        return spec_id_of(self.canonical())

    @classmethod
    def from_config(cls, config: Mapping[str, Any]) -> RewardSpec:
        """The reward part of a task config (goal, template, reward_transform, embedder.model), or a spec itself."""
        if "reward_transform" in config or "task" in config or "env" in config:
            embedder = config.get("embedder") or {}
            config = {
                "goal": config.get("goal"),
                "template": config.get("template"),
                "transform": config.get("reward_transform") or {},
                "model": embedder.get("model") if isinstance(embedder, Mapping) else None,
            }
        return cls.model_validate(dict(config))

    @classmethod
    def from_file(cls, path: str | Path) -> RewardSpec:
        """A task config or a spec, as YAML (or JSON, which YAML reads too)."""
        raw = yaml.safe_load(Path(path).read_text())
        if not isinstance(raw, Mapping):
            raise ValueError(f"{path} must hold a mapping")
        return cls.from_config(raw)
