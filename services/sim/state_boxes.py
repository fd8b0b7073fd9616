"""Each task's state box for the prompt lab: a few physical coordinates, what an env would report at a point of
them, the passive rest state, and the goal.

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


def _pendulum_point(values: Mapping[str, float]) -> State:
    theta, theta_dot = values["theta"], values["theta_dot"]
    obs = np.array([math.cos(theta), math.sin(theta), theta_dot], dtype=np.float32)
    upright_error = (theta + math.pi) % (2 * math.pi) - math.pi  # Gymnasium's angle_normalize
    return obs, {}, -(upright_error**2 + 0.1 * theta_dot**2)


def _burgers_point(values: Mapping[str, float]) -> State:
    l2 = values["observation_l2"]
    return np.zeros(10, dtype=np.float32), {"observation_l2": l2}, -l2


def _cylinder_point(values: Mapping[str, float]) -> State:
    c_p = values["C_P"]
    return np.zeros(21, dtype=np.float32), {"C_P": c_p}, -abs(c_p)


PENDULUM = StateBox(
    ranges={"theta": (-math.pi, math.pi), "theta_dot": (-8.0, 8.0)},
    rest={"theta": math.pi, "theta_dot": 0.0},
    goal={"theta": 0.0, "theta_dot": 0.0},
    distance_scale={"theta": 1.0, "theta_dot": 2.5},
    point=_pendulum_point,
)
# Burgers under zero control: the pulse decays slowly; its sensor L2 after 100 zero-action steps is 0.45-0.62
# (mean 0.54 over seeds 0-9); initial L2 reaches about 1.2, so the box spans 0 to 1.6.
BURGERS = StateBox(
    ranges={"observation_l2": (0.0, 1.6)},
    rest={"observation_l2": 0.54},
    goal={"observation_l2": 0.0},
    distance_scale={"observation_l2": 0.4},
    point=_burgers_point,
)
# The cylinder at xi = 0 (CylinderWake-v1): C_P about 1.11 (mean over the last 10 control steps; 1.46 at xi = -2,
# 0.34 at xi = 6: docs/results/cylinder-geometry.md).
CYLINDER = StateBox(
    ranges={"C_P": (-0.3, 2.2)},
    rest={"C_P": 1.11},
    goal={"C_P": 0.0},
    distance_scale={"C_P": 0.3},
    point=_cylinder_point,
)
