"""The cylinder task: cut the drag of a semi-cylinder by spinning a small cylinder beside it, on our
lattice-Boltzmann solver (`linguafluid.sim.envs.cylinder`, `.wake_batch`, `linguafluid.sim.physics.lbm`); the
physical metric is the configuration's power coefficient C_P. Its registrations (v0, v1, v2), the geometries behind
them, its record, the prompt lab's state box and the rollout plot's panels (the picture is the env's own vorticity
field with both bodies)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from linguafluid.sim.state_boxes import State, StateBox
from linguafluid.sim.task_record import Registration, SimTask

if TYPE_CHECKING:
    from linguafluid.sim.panels import Panels
    from linguafluid.sim.physics.lbm.flows import WakeGeometry
    from linguafluid.sim.trace import RolloutTrace

# The configurations behind the registered ids (Gymnasium's rule: changed dynamics, new version). v1 is the choice
# of the geometry study (studies/cylinder_geometry.py, docs/results/cylinder-geometry.md: candidate "surface-105"):
# the control cylinder beside the curved upstream surface, 105 deg from the rear axis (75 deg from the front
# stagnation point, 15 deg before the upper shoulder corner) and D/16 off it, with the regularized collision, which
# keeps the whole action range stable there (TRT diverges at xi = 6 next to the curved surface).
# v2 is v1's placement at a quarter of the lattice inflow velocity: the control range it needs (xi up to 24, where
# C_P crosses zero) moves the control surface at up to 12 U, and at U = 0.04 that is Mach 0.8; at U = 0.01 it is
# Mach 0.21, where C_P agrees with U = 0.005 up to xi = 24 (docs/results/cylinder-horizon.md).
# Each is WakeGeometry's arguments: the solver (and numba) is imported when a geometry is built, not at registration.
GEOMETRIES: dict[str, dict[str, Any]] = {
    "v0": {},
    "v1": {"control_at": (-0.1779, 0.6641), "collision": "regularized"},
    "v2": {"control_at": (-0.1779, 0.6641), "collision": "regularized", "inflow": 0.01},
}


def geometry(name: str) -> WakeGeometry:
    """The registered geometry `name` (v0, v1, v2)."""
    from linguafluid.sim.physics.lbm.flows import WakeGeometry

    if name not in GEOMETRIES:
        raise ValueError(f"unknown geometry {name!r}; known: {', '.join(GEOMETRIES)}")
    return WakeGeometry(**GEOMETRIES[name])


_ENV = "linguafluid.sim.envs.cylinder:CylinderWakeEnv"
_VECTOR_ENV = "linguafluid.sim.envs.cylinder:CylinderWakeVectorEnv"
REGISTRATIONS = {
    "LinguaFluid/CylinderWake-v0": Registration(_ENV, _VECTOR_ENV, {"geometry": "v0"}, 30),
    "LinguaFluid/CylinderWake-v1": Registration(_ENV, _VECTOR_ENV, {"geometry": "v1"}, 30),
    # v2's control problem: a window long enough for the controlled wake to settle (tU/D 2.1 to 14.1; the paper's
    # 1.5 D/U window ends inside the start-up transient), 120 decisions of 0.1 D/U, and a range that holds the
    # zero-power point (xi about 20) with room above it, the warm-ups xi0 = 0 and 6 inside (cylinder-horizon.md).
    "LinguaFluid/CylinderWake-v2": Registration(
        _ENV,
        _VECTOR_ENV,
        {"geometry": "v2", "xi_range": (-4.0, 24.0), "control_steps": 120, "control_interval": 0.1},
        120,
    ),
}


def _point(values: Mapping[str, float]) -> State:
    c_p = values["C_P"]
    return np.zeros(21, dtype=np.float32), {"C_P": c_p}, -abs(c_p)


# At xi = 0 (CylinderWake-v1): C_P about 1.11 (mean over the last 10 control steps; 1.46 at xi = -2, 0.34 at xi = 6:
# docs/results/cylinder-geometry.md).
STATE_BOX = StateBox(
    ranges={"C_P": (-0.3, 2.2)},
    rest={"C_P": 1.11},
    goal={"C_P": 0.0},
    distance_scale={"C_P": 0.3},
    point=_point,
)


def panels(trace: RolloutTrace) -> Panels:
    from linguafluid.sim.panels import stacked

    steps = trace.steps
    infos = trace.info
    figure, axes = stacked(4, 9)
    for key, label in (("C_P", "total"), ("C_P_body", "semi-cylinder"), ("C_P_control", "control cylinder")):
        axes[0].plot(steps, [info[key] for info in infos], label=label)
    axes[0].axhline(0.0, color="grey", lw=0.8)
    axes[0].set_ylabel("C_P (drag > 0)")
    axes[0].legend(fontsize=8)
    axes[1].plot(steps, np.asarray(trace.action)[:, 0])
    axes[1].set_ylabel("xi")
    axes[2].plot(steps, [info["control_power"] for info in infos])
    axes[2].set_ylabel("control power")
    return figure, axes[3]


TASK = SimTask(
    "cylinder",
    "LinguaFluid/CylinderWake-v1",
    physical_metric="C_P",
    registrations=REGISTRATIONS,
    state_box=STATE_BOX,
    rollout_panels=panels,
    worker_envs=2,  # one per core, one solver call per step (CylinderWakeVectorEnv)
    backends=("numba", "cuda"),
)
