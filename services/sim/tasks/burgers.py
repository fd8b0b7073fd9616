"""The Burgers task: 1D viscous Burgers control, controlgym's task at its defaults on our own solver
(`linguafluid.sim.envs.burgers`, `linguafluid.sim.physics.burgers`); the physical metric is the sensors' L2 norm.
Its registration, record, the prompt lab's state box and the rollout plot's panels (the picture is the env's own
space-time field)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
from linguafluid.sim.state_boxes import State, StateBox
from linguafluid.sim.task_record import Registration, SimTask

if TYPE_CHECKING:
    from linguafluid.sim.panels import Panels
    from linguafluid.sim.trace import RolloutTrace

ENV_ID = "LinguaFluid/Burgers-v0"
_ENVS = "linguafluid.sim.envs.burgers"


def _point(values: Mapping[str, float]) -> State:
    l2 = values["observation_l2"]
    return np.zeros(10, dtype=np.float32), {"observation_l2": l2}, -l2


# Under zero control the pulse decays slowly; its sensor L2 after 100 zero-action steps is 0.45-0.62 (mean 0.54
# over seeds 0-9); initial L2 reaches about 1.2, so the box spans 0 to 1.6.
STATE_BOX = StateBox(
    ranges={"observation_l2": (0.0, 1.6)},
    rest={"observation_l2": 0.54},
    goal={"observation_l2": 0.0},
    distance_scale={"observation_l2": 0.4},
    point=_point,
)


def panels(trace: RolloutTrace) -> Panels:
    from linguafluid.sim.panels import stacked

    steps = trace.steps
    field = np.array([info["state"] for info in trace.info])
    figure, axes = stacked(3, 8, sharex=False)
    image = axes[0].imshow(field.T, aspect="auto", origin="lower", cmap="RdBu_r", extent=(1, len(steps), 0, 1))
    figure.colorbar(image, ax=axes[0], label="u")
    axes[0].set_ylabel("x")
    axes[1].plot(steps, np.asarray(trace.action))
    axes[1].set_ylabel("actuators")
    return figure, axes[2]


TASK = SimTask(
    "burgers",
    ENV_ID,
    physical_metric="observation_l2",
    registrations={ENV_ID: Registration(f"{_ENVS}:BurgersEnv", f"{_ENVS}:BurgersVectorEnv", {}, 100)},
    state_box=STATE_BOX,
    rollout_panels=panels,
    worker_envs=4,
)
