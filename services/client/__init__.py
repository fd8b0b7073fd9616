"""The Python client of the LinguaFluid reward service, for any project: `pip install linguafluid` (no torch, no
SB3), plus `gymnasium` for the wrappers.

- `RewardClient`: `/reward`, `/embed` and the reward-spec routes (`register`, `spec`, `specs`, `score`, `check`),
  with retries, back-off and chunking.
- `SemanticReward`, `SemanticRewardVector`: gymnasium wrappers that train on a spec's reward (need gymnasium).
- `ScoredStates`: what `score` returns; `EmbedderUnavailableError`, `RewardRequestError`: what can go wrong.
- `RewardSpec`, `WeightedSpec`: the spec itself, or a weighted sum of specs (from `linguafluid.spec`).
"""

from __future__ import annotations

from typing import Any

from linguafluid.client.replicas import EmbedderUnavailableError, RewardRequestError
from linguafluid.client.reward_client import RewardClient, ScoredStates
from linguafluid.spec import RewardSpec, WeightedSpec

__all__ = [
    "EmbedderUnavailableError",
    "RewardClient",
    "RewardRequestError",
    "RewardSpec",
    "ScoredStates",
    "SemanticReward",
    "SemanticRewardVector",
    "WeightedSpec",
]


def __getattr__(name: str) -> Any:
    """The wrappers import gymnasium, which the client alone does not need: loaded on first use."""
    if name in ("SemanticReward", "SemanticRewardVector"):
        from linguafluid.client import wrappers

        return getattr(wrappers, name)
    raise AttributeError(f"module 'linguafluid.client' has no attribute {name!r}")
