"""`LinguaFluid/CylinderWake-v0`, `-v1` and `-v2`: cut the drag of a semi-cylinder by spinning a small cylinder
beside it.

v1 (the cylinder task's env) differs from v0, described below, only in where the control cylinder sits and in the
collision operator: see the task's GEOMETRIES (`linguafluid.sim.tasks.cylinder`) and
docs/results/cylinder-geometry.md. v2 is v1's placement at a quarter of the lattice velocity, with 120 control
steps of 0.1 D/U and xi in [-4, 24] (docs/results/cylinder-horizon.md).

`WakeBatch` holds the physics of n envs in one Simulation: `CylinderWakeEnv` is it at n = 1, and
`CylinderWakeVectorEnv` (the ids' `vector_entry_point`) steps all its envs in one solver call.

Geometry (lattice units, x downstream, y up; see `WakeGeometry`):
- Domain 16 D x 6 D (768 x 288 cells, D = 48): uniform inflow U on the left (non-equilibrium extrapolation),
  convective outlet holding the far-field pressure on the right, free-slip top and bottom (blockage D/H = 1/6);
  absorbing layers (1 D at the inlet, 2 D at the outlet, D/2 along the walls; see lbm/sponge.py) take up the
  start-up pressure waves, which would otherwise swing the drag by several times its mean.
- Main body: a semi-cylinder of diameter D, curved side upstream, flat base facing downstream, base 4 D from the
  inlet, on the centre line. A D-section sheds a wake from fixed corners, so the control acts on a well-defined
  shear layer.
- Control cylinder: diameter d = D/4 (12 cells: the smallest that Bouzidi walls resolve well), its surface D/16
  behind the base, its top flush with the upper shoulder, so it sits in the upper separating shear layer.
- Re = U D / nu = 500 with U = 0.04 (tau = 0.5115, TRT with Lambda = 1/4).

Control: the action is xi in [-4, 6]; the control cylinder turns at theta_dot = xi U / (2 r) (r = d/2, so its
surface moves at xi U / 2). xi > 0 turns it clockwise: its top, in the shear layer, moves downstream. A new xi is
reached linearly over 0.01 D/U (12 lattice steps) so that jumps do not launch pressure waves. Reversed spin
stops at -4: sustained xi = -5, whose surface runs upstream at 2.5 U against the shear layer, diverges at this
resolution (tau = 0.5115).

Episode: from rest, a warm-up with xi = xi0 (the spin ramps up over the first 0.5 D/U) runs to tU/D = 2.1, with the
result cached on disk (and in memory) per configuration (xi0 a list: each episode draws its warm-up from it, with
the env's seeded generator, to train from more than one); then 30 control steps of 0.05 D/U (60 lattice steps)
from tU/D = 2.1 to 3.6, after which the episode is truncated.

Observation (21 float32): the pressure coefficient (p - p_inf) / (rho U^2 / 2) at 20 probes in the near wake, on a
grid of x = 0.5, 1, 1.5, 2, 3 D behind the base and y = -0.75, -0.25, 0.25, 0.75 D about the axis, then xi / 6.

Reward: -|C_P|, where C_P = F_x U / (rho U^3 D) = F_x / (rho U^2 D) is the propulsive power coefficient of the whole
configuration (net streamwise force on both bodies, positive for drag), averaged over the control step.
info: C_P, C_P_body and C_P_control (each body's share), forces ((2, 2): [body, control] x [F_x, F_y] over
rho U^2 D), torque (on the control cylinder, over rho U^2 D^2), control_power (power the motor supplies, over
rho U^3 D; slightly negative at small |xi|, where the shear layer itself turns the cylinder), xi, time (tU/D).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from linguafluid.sim.envs import warmup_store
from linguafluid.sim.envs.vector import BatchedVectorEnv, EnvGenerators
from linguafluid.sim.envs.wake_batch import (  # the batch and the schedule (importable from here too)
    CONTROL_INTERVAL,
    CONTROL_STEPS,
    WARMUP_END,
    XI_MAX,
    XI_MIN,
    WakeBatch,
)
from linguafluid.sim.physics.lbm.flows import WakeGeometry
from linguafluid.sim.physics.lbm.simulation import Backend

__all__ = [
    "CONTROL_INTERVAL",
    "CONTROL_STEPS",
    "WARMUP_END",
    "XI_MAX",
    "XI_MIN",
    "CylinderWakeEnv",
    "CylinderWakeVectorEnv",
    "WakeBatch",
]


class CylinderWakeEnv(gym.Env[np.ndarray, np.ndarray]):
    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 20}  # noqa: RUF012  (Gymnasium's own attribute)
    _warmups = warmup_store.MEMORY  # the shared in-memory warm-up cache (tests clear it)

    def __init__(
        self,
        *,
        xi0: float | Sequence[float] = 0.0,
        geometry: WakeGeometry | str = "v0",
        dtype: str = "float32",
        backend: Backend = "numba",
        render_mode: str | None = None,
        xi_range: tuple[float, float] = (XI_MIN, XI_MAX),
        control_steps: int = CONTROL_STEPS,
        control_interval: float = CONTROL_INTERVAL,
    ) -> None:
        """xi0: the warm-up every episode starts from, or a list that each episode draws one from (a reset's
        {"xi0": value} option overrides it); geometry: a WakeGeometry, or the name of a registered one
        ("v0", "v1", "v2"); backend: the solver's, "numba" (CPU) or "cuda" (GPU, the state staying on the device
        between steps); xi_range: the action box; control_steps, control_interval: the episode is truncated after
        this many control steps of this many D/U."""
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        self.batch = WakeBatch(
            1,
            geometry=geometry,
            dtype=dtype,
            backend=backend,
            xi_range=xi_range,
            control_steps=control_steps,
            control_interval=control_interval,
        )
        self.geometry, self.sim = self.batch.geometry, self.batch.sim
        self.xi_min, self.xi_max = self.batch.xi_min, self.batch.xi_max
        self.warmups = self.batch.check_warmups(xi0)
        self.xi0 = self.warmups[0] if len(self.warmups) == 1 else self.warmups  # as given: a rate, or the list
        self.render_mode = render_mode
        self.action_space = self.batch.action_space
        self.observation_space = self.batch.observation_space
        self.control_interval = control_interval
        self.max_steps = control_steps
        self.steps_per_control = self.batch.steps_per_control

    def spin_of(self, xi: float) -> float:
        return self.batch.spin_of(xi)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """options: {"xi0": value} starts this episode from the warm-up at that rotation rate."""
        super().reset(seed=seed)
        return self.batch.reset(0, self.batch.episode_xi0(options or {}, self.warmups, self.np_random))

    def step(self, action: np.ndarray):
        forces = self.batch.advance({0: self.batch.target(action)})
        return self.batch.finish(0, forces[0])

    def render(self) -> np.ndarray | None:
        return self.image() if self.render_mode == "rgb_array" else None

    def image(self) -> np.ndarray:
        return self.batch.image(0)


class CylinderWakeVectorEnv(BatchedVectorEnv):
    """`num_envs` cylinder envs in one Simulation, each step one solver call (numba runs one env per thread).
    Equal, bit for bit, to as many CylinderWakeEnv seeded alike; Gymnasium's `vector_entry_point` of the ids."""

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 20}  # noqa: RUF012  (Gymnasium's own attribute)

    def __init__(
        self,
        num_envs: int = 1,
        *,
        xi0: float | Sequence[float] = 0.0,
        geometry: WakeGeometry | str = "v0",
        dtype: str = "float32",
        backend: Backend = "numba",
        render_mode: str | None = None,
        xi_range: tuple[float, float] = (XI_MIN, XI_MAX),
        control_steps: int = CONTROL_STEPS,
        control_interval: float = CONTROL_INTERVAL,
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
    ) -> None:
        """As CylinderWakeEnv; max_episode_steps (what the registration passes) must equal control_steps."""
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        if max_episode_steps not in (None, control_steps):
            raise ValueError(f"max_episode_steps {max_episode_steps} differs from control_steps {control_steps}")
        self.batch = WakeBatch(
            num_envs,
            geometry=geometry,
            dtype=dtype,
            backend=backend,
            xi_range=xi_range,
            control_steps=control_steps,
            control_interval=control_interval,
        )
        super().__init__(num_envs, self.batch.observation_space, self.batch.action_space, autoreset_mode)
        self.warmups = self.batch.check_warmups(xi0)
        self.xi0 = self.warmups[0] if len(self.warmups) == 1 else self.warmups  # as given: a rate, or the list
        self.generators = EnvGenerators(num_envs)  # each env's draws of its warm-ups, as the single env's np_random
        self.render_mode = render_mode

    def reset_env(self, env: int, seed: int | None, options: dict[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        rng = self.generators.for_episode(env, seed)
        return self.batch.reset(env, self.batch.episode_xi0(options, self.warmups, rng))

    def step_envs(self, actions: np.ndarray, stepping: np.ndarray) -> dict[int, tuple]:
        targets = {int(env): self.batch.target(actions[env]) for env in np.flatnonzero(stepping)}
        forces = self.batch.advance(targets)
        return {env: self.batch.finish(env, forces[env]) for env in targets}

    def image(self, env: int = 0) -> np.ndarray:
        """One env's picture (what the single env's `image()` draws)."""
        return self.batch.image(env)

    def render(self) -> tuple[np.ndarray, ...] | None:
        return tuple(self.batch.image(env) for env in range(self.num_envs)) if self.render_mode else None
