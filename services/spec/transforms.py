"""Reward transforms over unit embeddings, chosen per spec (`transform:`, a config's `reward_transform:`).

- raw:        cos(phi(g), phi(s)), the paper's reward.
- minmax:     (cos(g, s) - cos(g, worst)) / (cos(g, best) - cos(g, worst)), between two anchor sentences that
              describe the best and the worst states: a monotone rescaling that spreads the useful range to [0, 1].
- contrast:   cos(g, s) - cos(a, s), against an anti-goal sentence a (`baseline`, e.g. the rest state): a
              sentence earns reward for being like the goal *and* unlike the state to leave.
- projection: VLM-RM's goal-baseline regularisation (Rocamonde et al. 2023): with unit embeddings g (goal) and
              b (baseline prompt), d = g - b, P = alpha d d^T / |d|^2 + (1 - alpha) I, r = 1 - |(x - g) P|^2 / 2;
              alpha = 0 gives back the raw cosine (up to the factor 1 - |x - g|^2 / 2 = cos).

Any kind takes a `shift`, a constant added to every reward (default 0). It changes no ranking, only the sign where
that matters: on an env that ends an episode on failure (CartPole) a reward below 0 anywhere makes ending early
pay, on one that ends it on success (MountainCar, Acrobot) a reward above 0 before success makes waiting pay. The
judging checks (`quits`, `stalls`) say which shift removes either; proposals set it.

A transform names the anchor sentences it needs beside the goal (`anchors`) and maps the unit vectors of the goal,
the anchors and the states to rewards (`apply`): whoever holds vectors (the embedder, a test) embeds
[goal, *anchors, *states] in one pass and applies it. Pure numpy: no torch, no HTTP.
"""

from __future__ import annotations

from typing import Literal, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

MAX_SHIFT = 10.0  # cosines lie in [-1, 1] and every transform's rewards within a few units: a larger shift is a typo


class TransformError(ValueError):
    """A transform cannot score with this goal and model (anchors in the wrong order, goal == baseline)."""


def cosine_rewards(goal: np.ndarray, states: np.ndarray) -> np.ndarray:
    """cos(goal, s_i) for unit vectors: float32 results that depend on each pair only.

    A BLAS matrix-vector product may sum a row differently depending on its position, so the same sentence could
    score differently in two requests. Here the float32 products are exact in float64 and each row is summed by
    numpy's per-row pairwise reduction, which does the same arithmetic for every row.
    """
    products = states.astype(np.float64) * goal.astype(np.float64)
    return np.clip(products.sum(axis=1), -1.0, 1.0).astype(np.float32)


class RewardTransform(Protocol):
    name: str
    anchors: tuple[str, ...]

    def apply(self, goal: np.ndarray, anchors: np.ndarray, states: np.ndarray) -> np.ndarray: ...


class TransformSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")

    kind: Literal["raw", "minmax", "contrast", "projection"] = "raw"
    best: str | None = Field(default=None, min_length=1)  # minmax: a sentence of the best state
    worst: str | None = Field(default=None, min_length=1)  # minmax: a sentence of the worst state
    baseline: str | None = Field(default=None, min_length=1)  # projection: the baseline; contrast: the anti-goal
    alpha: float = Field(default=0.5, ge=0, le=1)
    shift: float = Field(default=0.0, ge=-MAX_SHIFT, le=MAX_SHIFT, allow_inf_nan=False)  # added to every reward

    @model_validator(mode="after")
    def _has_its_anchors(self) -> TransformSpec:
        if self.kind == "minmax" and not (self.best and self.worst):
            raise ValueError("the minmax transform needs 'best' and 'worst' anchor sentences")
        if self.kind in ("contrast", "projection") and not self.baseline:
            raise ValueError(f"the {self.kind} transform needs a 'baseline' sentence")
        return self

    def canonical(self) -> dict[str, object]:
        """Only the fields this kind reads: two specs that score alike compare (and hash) alike."""
        used = {"raw": (), "minmax": ("best", "worst"), "contrast": ("baseline",), "projection": ("baseline", "alpha")}
        shifted = {"shift": self.shift} if self.shift else {}  # a spec without one keeps the id it always had
        return {"kind": self.kind, **{name: getattr(self, name) for name in used[self.kind]}, **shifted}

    def build(self) -> RewardTransform:
        unshifted = self._build_kind()
        return Shifted(unshifted, self.shift) if self.shift else unshifted

    def _build_kind(self) -> RewardTransform:
        if self.kind == "raw":
            return RawCosine()
        if self.kind == "minmax":
            assert self.best and self.worst
            return MinMaxBetweenAnchors(self.best, self.worst)
        assert self.baseline
        if self.kind == "contrast":
            return ContrastWithAntiGoal(self.baseline)
        return GoalBaselineProjection(self.baseline, self.alpha)


class RawCosine:
    name = "raw"
    anchors: tuple[str, ...] = ()

    def apply(self, goal: np.ndarray, anchors: np.ndarray, states: np.ndarray) -> np.ndarray:
        return cosine_rewards(goal, states).astype(np.float64)


class MinMaxBetweenAnchors:
    def __init__(self, best: str, worst: str) -> None:
        self.anchors: tuple[str, ...] = (best, worst)
        self.name = "minmax"

    def apply(self, goal: np.ndarray, anchors: np.ndarray, states: np.ndarray) -> np.ndarray:
        high, low = cosine_rewards(goal, anchors).astype(np.float64)
        if high <= low:
            best, worst = self.anchors
            raise TransformError(f"anchor {best!r} does not score above {worst!r} for this goal and model")
        return (cosine_rewards(goal, states).astype(np.float64) - low) / (high - low)


class ContrastWithAntiGoal:
    def __init__(self, anti_goal: str) -> None:
        self.anchors: tuple[str, ...] = (anti_goal,)
        self.name = "contrast"

    def apply(self, goal: np.ndarray, anchors: np.ndarray, states: np.ndarray) -> np.ndarray:
        towards = cosine_rewards(goal, states).astype(np.float64)
        away = cosine_rewards(anchors[0], states).astype(np.float64)
        return towards - away


class GoalBaselineProjection:
    def __init__(self, baseline: str, alpha: float) -> None:
        self.anchors: tuple[str, ...] = (baseline,)
        self.alpha = alpha
        self.name = f"projection(alpha={alpha:g})"

    def apply(self, goal: np.ndarray, anchors: np.ndarray, states: np.ndarray) -> np.ndarray:
        g, b, x = goal.astype(np.float64), anchors[0].astype(np.float64), states.astype(np.float64)
        direction = g - b
        norm2 = float(np.sum(direction * direction))
        if norm2 == 0:
            raise TransformError("the goal and the baseline embed identically: no direction to project on")
        residual = x - g
        # per-row sums, not `residual @ direction`: a BLAS matrix-vector product may sum a row differently by its
        # position and the batch's size, and a sentence's reward must not depend on its neighbours
        along = np.sum(residual * direction, axis=1)[:, None] * direction[None, :] / norm2
        projected = self.alpha * along + (1 - self.alpha) * residual  # (x - g) P, P symmetric
        return 1.0 - 0.5 * np.sum(projected**2, axis=1)


class Shifted:
    """Another transform's rewards plus a constant."""

    def __init__(self, inner: RewardTransform, shift: float) -> None:
        self.inner, self.shift = inner, shift
        self.anchors = inner.anchors
        self.name = f"{inner.name}{shift:+g}"

    def apply(self, goal: np.ndarray, anchors: np.ndarray, states: np.ndarray) -> np.ndarray:
        return self.inner.apply(goal, anchors, states) + self.shift
