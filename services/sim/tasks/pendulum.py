"""The pendulum task: Gymnasium's Pendulum-v1 (its own reward is the physical metric), on our batched vector env.
Its record, the prompt lab's state box, the rollout plot's panels and the dashboard's picture."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from linguafluid.sim.envs.pendulum import pendulum_vector_env
from linguafluid.sim.state_boxes import State, StateBox
from linguafluid.sim.task_record import SimTask

if TYPE_CHECKING:
    from linguafluid.sim.panels import Panels
    from linguafluid.sim.trace import RolloutTrace

FRAME_SIZE = 160  # pixels a side


def _point(values: Mapping[str, float]) -> State:
    theta, theta_dot = values["theta"], values["theta_dot"]
    obs = np.array([math.cos(theta), math.sin(theta), theta_dot], dtype=np.float32)
    upright_error = (theta + math.pi) % (2 * math.pi) - math.pi  # Gymnasium's angle_normalize
    return obs, {}, -(upright_error**2 + 0.1 * theta_dot**2)


STATE_BOX = StateBox(
    ranges={"theta": (-math.pi, math.pi), "theta_dot": (-8.0, 8.0)},
    rest={"theta": math.pi, "theta_dot": 0.0},
    goal={"theta": 0.0, "theta_dot": 0.0},
    distance_scale={"theta": 1.0, "theta_dot": 2.5},
    point=_point,
)


def frame(env: Any) -> np.ndarray:
    """The pendulum as Gymnasium's Pendulum-v1 defines it (theta = 0 upright, counter-clockwise positive): a dark
    rod from the pivot, a red bob, and a grey ring where the bob can be. Numpy alone: milliseconds a frame."""
    theta = float(env.unwrapped.state[0])
    n = FRAME_SIZE
    y, x = np.mgrid[0:n, 0:n].astype(np.float64)
    centre, length = n / 2, 0.4 * n
    tip = np.array([centre - length * np.sin(theta), centre - length * np.cos(theta)])  # (x, y), y down
    image = np.full((n, n, 3), 255, dtype=np.uint8)
    ring = np.abs(np.hypot(x - centre, y - centre) - length) < 0.8
    image[ring] = (210, 210, 210)
    along = np.clip(((x - centre) * (tip[0] - centre) + (y - centre) * (tip[1] - centre)) / length**2, 0.0, 1.0)
    rod = np.hypot(x - centre - along * (tip[0] - centre), y - centre - along * (tip[1] - centre)) < 3.0
    image[rod] = (60, 60, 60)
    image[np.hypot(x - tip[0], y - tip[1]) < 9.0] = (200, 40, 40)
    image[np.hypot(x - centre, y - centre) < 3.5] = (0, 0, 0)
    return image


def panels(trace: RolloutTrace) -> Panels:
    from linguafluid.sim.panels import stacked

    steps = trace.steps
    obs = np.asarray(trace.obs)
    figure, axes = stacked(4, 8)
    axes[0].plot(steps, np.arctan2(obs[:, 1], obs[:, 0]))
    axes[0].set_ylabel("theta")
    axes[1].plot(steps, obs[:, 2])
    axes[1].set_ylabel("theta_dot")
    axes[2].plot(steps, np.asarray(trace.action)[:, 0])
    axes[2].set_ylabel("torque")
    return figure, axes[3]


TASK = SimTask(
    "pendulum",
    "Pendulum-v1",
    physical_metric="reward",
    state_box=STATE_BOX,
    rollout_panels=panels,
    frame=frame,
    vector_env=pendulum_vector_env,
)
