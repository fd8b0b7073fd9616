"""Reward specs: state -> sentence templates, reward transforms, the spec that combines them, and weighted sums of
specs.

One implementation, shared by the embedder (which serves specs), the trainer (whose configs produce them) and
`linguafluid.client`. Imports numpy, pydantic and PyYAML only: no torch, SB3 or gymnasium.
"""

from linguafluid.spec.reward_spec import LabelSpec, RewardSpec, TemplateSpec
from linguafluid.spec.templates import LIMITS, StateTemplate, TemplateError, TemplateLimits
from linguafluid.spec.transforms import RewardTransform, TransformError, TransformSpec, cosine_rewards
from linguafluid.spec.weighted import SpecPart, WeightedSpec

__all__ = [
    "LIMITS",
    "LabelSpec",
    "RewardSpec",
    "RewardTransform",
    "SpecPart",
    "StateTemplate",
    "TemplateError",
    "TemplateLimits",
    "TemplateSpec",
    "TransformError",
    "TransformSpec",
    "WeightedSpec",
    "cosine_rewards",
]
