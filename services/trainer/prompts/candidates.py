"""The candidates a lab judges: (model, goal, template, transform) from a file of candidates, or the config's reward
crossed with files of templates and goals; and a judged candidate's record (`Candidate`)."""

from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from linguafluid.spec import RewardSpec, TemplateSpec, TransformSpec
from linguafluid.trainer.config import ConfigError, TaskConfig
from linguafluid.trainer.prompts.analysis import Analysis, AttractorCheck, Profile
from pydantic import BaseModel, ConfigDict, ValidationError


class CandidateSpec(BaseModel):
    """One semantic reward to judge: the four things a config's reward is made of."""

    model_config = ConfigDict(extra="forbid")

    name: str
    model: str | None = None  # None: the embedder's default
    goal: str
    template: TemplateSpec
    reward_transform: TransformSpec = TransformSpec()

    def reward_spec(self) -> RewardSpec:
        """The spec the lab registers and scores this candidate by."""
        return RewardSpec(goal=self.goal, template=self.template, transform=self.reward_transform, model=self.model)

    @classmethod
    def of_config(cls, config: TaskConfig, name: str = "config", model: str | None = None) -> CandidateSpec:
        if config.reward_parts is not None or config.goal is None or config.template is None:
            raise ConfigError(
                f"the lab judges a config's goal and template; this {config.task} config has "
                + (
                    "reward_parts: judge its weighted spec with POST /v1/specs/{id}/check"
                    if config.reward_parts
                    else "no semantic reward"
                )
            )
        return cls(
            name=name,
            model=model or config.embedder.model,
            goal=config.goal,
            template=config.template,
            reward_transform=config.reward_transform,
        )


def load_candidates(path: Path) -> list[CandidateSpec]:
    """A YAML list of candidates: {name, goal, template: {format, quantities, labels}, reward_transform?, model?}."""
    raw = yaml.safe_load(path.read_text())
    if not isinstance(raw, list) or not raw:
        raise ConfigError(f"{path}: expected a list of candidates (name, goal, template, reward_transform, model)")
    try:
        specs = [CandidateSpec.model_validate(item) for item in raw]
        for spec in specs:
            spec.template.build()
    except (ValidationError, ValueError) as error:
        raise ConfigError(f"{path}: {error}") from None
    return specs


def load_templates(config: TaskConfig, path: Path | None) -> dict[str, TemplateSpec]:
    if path is None:
        if config.template is None:
            raise ConfigError(f"the {config.task} config has no template to vary: give one, or --templates FILE")
        return {"config": config.template}
    raw = yaml.safe_load(path.read_text())
    if not isinstance(raw, dict) or not raw:
        raise ConfigError(f"{path}: expected a mapping of template name -> template (format, quantities, labels)")
    templates = {name: TemplateSpec.model_validate(spec) for name, spec in raw.items()}
    for template in templates.values():
        template.build()
    return templates


def load_goals(config: TaskConfig, path: Path | None) -> list[str]:
    if path is None:
        if config.goal is None:
            raise ConfigError(f"the {config.task} config has no goal sentence: give one, or --goals FILE")
        return [config.goal]
    goals = [line.strip() for line in path.read_text().splitlines() if line.strip() and not line.startswith("#")]
    if not goals:
        raise ConfigError(f"{path} holds no goal sentences (one per line)")
    return goals


def cross_candidates(
    config: TaskConfig, models: list[str | None], goals: list[str], templates: dict[str, TemplateSpec]
) -> list[CandidateSpec]:
    """The config's own reward first, then every other (model, goal, template) with the config's transform."""
    own = CandidateSpec.of_config(config)
    specs = [own]
    for model, goal, (name, template) in itertools.product(models, goals, templates.items()):
        spec = CandidateSpec(
            name=name, model=model, goal=goal, template=template, reward_transform=config.reward_transform
        )
        if (spec.model or own.model, spec.goal, spec.template) != (own.model, own.goal, own.template):
            specs.append(spec)
    return specs


@dataclass
class Candidate:
    spec: CandidateSpec
    served_model: str
    analysis: Analysis  # over every sampled state
    box_tau: float
    rollout_tau: float
    attractor: AttractorCheck | None
    profiles: list[Profile]
    sentences_per_1e5_steps: float  # distinct sentences in the rollouts, scaled to 1e5 steps
    verdict: str = "ok"
    reasons: list[str] = field(default_factory=list)
    # tau over each rollout policy's states alone ("random", "zero", "trained")
    policy_tau: dict[str, float] = field(default_factory=dict)
    physical: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    semantic: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    termination: str | None = None  # how the env ends an episode early, read off the rollouts (judging.termination_of)
    terminal: np.ndarray | None = field(repr=False, default=None)  # the samples that ended one

    def summary(self) -> dict[str, Any]:
        return {
            "name": self.spec.name,
            "model": self.served_model,
            "goal": self.spec.goal,
            "template": self.spec.template.model_dump(),
            "reward_transform": self.spec.reward_transform.model_dump(exclude_none=True),
            "verdict": self.verdict,
            "termination": self.termination,
            "reasons": self.reasons,
            "box_kendall_tau": self.box_tau,
            "rollout_kendall_tau": self.rollout_tau,
            "kendall_tau_by_policy": self.policy_tau,
            "attractor": asdict(self.attractor) if self.attractor else None,
            "sentences_per_1e5_steps": self.sentences_per_1e5_steps,
            "analysis": asdict(self.analysis),
            "profiles": [asdict(p) for p in self.profiles],
        }
