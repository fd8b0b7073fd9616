"""What a state box is, for the prompt lab: a few physical coordinates of a task, what an env would report at a
point of them, the passive rest state, and the goal. Each task module declares its own (`STATE_BOX`).

A point of the box maps to the (observation, info, physical reward) an env would give there, so a template can be
scored over the whole box rather than only where some policy happened to go. The rest state is where the system
settles with zero action (the attractor that a bad reward may prefer to the goal).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

State = tuple[np.ndarray, dict[str, Any], float]


@dataclass(frozen=True)
class StateBox:
    ranges: Mapping[str, tuple[float, float]]  # coordinate -> (low, high)
    rest: Mapping[str, float]  # the zero-action fixed point
    goal: Mapping[str, float]
    distance_scale: Mapping[str, float]  # a coordinate difference of this size counts as 1 in `distance`
    point: Callable[[Mapping[str, float]], State]

    def distance(self, a: Mapping[str, float], b: Mapping[str, float]) -> float:
        """Euclidean distance in units of `distance_scale` (the pendulum: radians, and 2.5 rad/s counts as 1 rad)."""
        return math.sqrt(sum(((a[k] - b[k]) / self.distance_scale[k]) ** 2 for k in self.ranges))
