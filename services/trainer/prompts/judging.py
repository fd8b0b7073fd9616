"""A candidate: its figures, and the verdict the thresholds of `linguafluid.spec.judging` give them."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
from linguafluid.spec.judging import (
    MIN_SPREAD,
    MIN_TAU,
    misaimed_reason,
    termination_failures,
    trap_reasons,
    verdict_of,
)
from linguafluid.trainer.prompts.analysis import Analysis, AttractorCheck, Profile
from linguafluid.trainer.prompts.candidates import CandidateSpec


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


def judge(candidate: Candidate) -> tuple[str, list[str]]:
    """`ok`, or the failing checks joined by '+', with one reason per failed check (linguafluid.spec.judging)."""
    failures: dict[str, str] = {}
    a = candidate.attractor
    if a is not None:
        trap = trap_reasons(
            a.rest_percentile, a.rest_physical_percentile, a.rest_margin, a.physical_margin, "the goal's neighbourhood"
        )
        if trap:
            failures["trapped"] = "; ".join(trap)
        if reason := misaimed_reason(a.goal_excess):
            failures["misaimed"] = reason
    if candidate.analysis.spread < MIN_SPREAD:
        failures["flat"] = f"the reward hardly varies (std {candidate.analysis.spread:.2e})"
    # the box's states where the task declares a box, else the rollouts' (a task that is not ours)
    tau, where = (
        (candidate.box_tau, "the box's") if not math.isnan(candidate.box_tau) else (candidate.rollout_tau, "rollout")
    )
    if not math.isnan(tau) and tau < MIN_TAU:
        failures["weak"] = f"it ranks {where} states with tau {tau:.2f} (needs {MIN_TAU})"
    failures.update(termination_failures(candidate.semantic, candidate.termination, candidate.terminal))
    return verdict_of(failures)
