"""Reward transforms over the embedder's output, chosen per config (`reward_transform:`) or compared by `prompts`.

- raw:        cos(phi(g), phi(s)), the paper's reward.
- minmax:     (cos(g, s) - cos(g, worst)) / (cos(g, best) - cos(g, worst)), between two anchor sentences that
              describe the best and the worst states: a monotone rescaling that spreads the useful range to [0, 1].
- contrast:   cos(g, s) - cos(a, s), against an anti-goal sentence a (`baseline`, e.g. the rest state): a
              sentence earns reward for being like the goal *and* unlike the state to leave.
- projection: VLM-RM's goal-baseline regularisation (Rocamonde et al. 2023): with unit embeddings g (goal) and
              b (baseline prompt), d = g - b, P = alpha d d^T / |d|^2 + (1 - alpha) I, r = 1 - |(x - g) P|^2 / 2;
              alpha = 0 gives back the raw cosine (up to the factor 1 - |x - g|^2 / 2 = cos).
"""

from __future__ import annotations

from typing import Literal, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field


class RewardBackend(Protocol):
    def rewards(self, goal: str, descriptions: list[str]) -> np.ndarray: ...
    def embed(self, texts: list[str]) -> np.ndarray: ...


class TransformError(ValueError):
    """A transform cannot score with this goal and model (anchors in the wrong order, goal == baseline)."""


class TransformConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    kind: Literal["raw", "minmax", "contrast", "projection"] = "raw"
    best: str | None = None  # minmax: a sentence of the best state
    worst: str | None = None  # minmax: a sentence of the worst state
    baseline: str | None = None  # projection: the baseline prompt; contrast: the anti-goal sentence
    alpha: float = Field(default=0.5, ge=0, le=1)

    def build(self) -> RewardTransform:
        if self.kind == "raw":
            return RawCosine()
        if self.kind == "minmax":
            if not (self.best and self.worst):
                raise ValueError("the minmax transform needs 'best' and 'worst' anchor sentences")
            return MinMaxBetweenAnchors(self.best, self.worst)
        if not self.baseline:
            raise ValueError(f"the {self.kind} transform needs a 'baseline' sentence")
        if self.kind == "contrast":
            return ContrastWithAntiGoal(self.baseline)
        return GoalBaselineProjection(self.baseline, self.alpha)


class RewardTransform(Protocol):
    name: str

    def __call__(self, backend: RewardBackend, goal: str, descriptions: list[str]) -> np.ndarray: ...


class RawCosine:
    name = "raw"

    def __call__(self, backend: RewardBackend, goal: str, descriptions: list[str]) -> np.ndarray:
        return backend.rewards(goal, descriptions)


class MinMaxBetweenAnchors:
    def __init__(self, best: str, worst: str) -> None:
        self.best, self.worst = best, worst
        self.name = "minmax"

    def __call__(self, backend: RewardBackend, goal: str, descriptions: list[str]) -> np.ndarray:
        scored = backend.rewards(goal, [self.best, self.worst, *descriptions])
        high, low, raw = scored[0], scored[1], scored[2:]
        if high <= low:
            raise TransformError(f"anchor {self.best!r} does not score above {self.worst!r} for this goal and model")
        return (raw - low) / (high - low)


class ContrastWithAntiGoal:
    def __init__(self, anti_goal: str) -> None:
        self.anti_goal = anti_goal
        self.name = "contrast"

    def __call__(self, backend: RewardBackend, goal: str, descriptions: list[str]) -> np.ndarray:
        towards = backend.rewards(goal, descriptions)
        away = backend.rewards(self.anti_goal, descriptions)
        return towards - away


class GoalBaselineProjection:
    def __init__(self, baseline: str, alpha: float) -> None:
        self.baseline, self.alpha = baseline, alpha
        self.name = f"projection(alpha={alpha:g})"

    def __call__(self, backend: RewardBackend, goal: str, descriptions: list[str]) -> np.ndarray:
        vectors = backend.embed([goal, self.baseline, *descriptions]).astype(np.float64)
        g, b, x = vectors[0], vectors[1], vectors[2:]
        direction = g - b
        norm2 = float(direction @ direction)
        if norm2 == 0:
            raise TransformError("the goal and the baseline embed identically: no direction to project on")
        residual = x - g
        along = (residual @ direction)[:, None] * direction[None, :] / norm2
        projected = self.alpha * along + (1 - self.alpha) * residual  # (x - g) P, P symmetric
        return 1.0 - 0.5 * np.sum(projected**2, axis=1)
