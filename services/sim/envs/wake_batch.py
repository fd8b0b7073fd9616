"""The physics of n `LinguaFluid/CylinderWake` envs in one lattice-Boltzmann Simulation (`WakeBatch`) and the
control schedule's constants: what `linguafluid.sim.envs.cylinder`'s two envs share. The env is described there;
its warm-up flows are kept by `linguafluid.sim.envs.warmup_store`, and the geometries behind the registered ids
are the task's (`linguafluid.sim.tasks.cylinder.GEOMETRIES`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from linguafluid.sim.envs import warmup_store
from linguafluid.sim.physics.lbm import Simulation, SimulationState
from linguafluid.sim.physics.lbm.flows import WakeGeometry
from linguafluid.sim.physics.lbm.simulation import Backend
from linguafluid.sim.render import colormap_image
from tqdm import tqdm

XI_MAX = 6.0  # the paper's largest rotation rate
XI_MIN = -4.0  # reversed spin: sustained xi below about -5 diverges at this resolution (measured), so -4
WARMUP_END = 2.1  # tU/D where control starts
CONTROL_INTERVAL = 0.05  # in D/U
CONTROL_STEPS = 30
SPIN_UP = 0.5  # D/U over which the warm-up spin ramps up from rest
ACTION_RAMP = 0.01  # D/U over which a new xi is reached
PROBE_X = (0.5, 1.0, 1.5, 2.0, 3.0)  # D behind the base
PROBE_Y = (-0.75, -0.25, 0.25, 0.75)  # D about the axis


class WakeBatch:
    """n envs of the cylinder task in one Simulation: the physics and the per-env bookkeeping that
    CylinderWakeEnv (n = 1) and CylinderWakeVectorEnv (n envs, one solver call per step) share."""

    def __init__(
        self,
        n_envs: int,
        *,
        geometry: WakeGeometry | str,
        dtype: str,
        backend: Backend,
        xi_range: tuple[float, float],
        control_steps: int,
        control_interval: float,
    ) -> None:
        if isinstance(geometry, str):
            from linguafluid.sim.tasks.cylinder import geometry as registered_geometry

            geometry = registered_geometry(geometry)
        self.geometry = geometry
        self.xi_min, self.xi_max = (float(v) for v in xi_range)
        if not (np.isfinite(self.xi_min) and np.isfinite(self.xi_max) and self.xi_min < 0 < self.xi_max):
            raise ValueError(f"xi_range must be finite with xi_min < 0 < xi_max, got {xi_range}")
        if control_steps < 1:
            raise ValueError(f"control_steps must be at least 1, got {control_steps}")
        if not control_interval > 0:
            raise ValueError(f"control_interval must be positive, got {control_interval}")
        if backend not in ("numba", "cuda"):
            raise ValueError(f"backend must be 'numba' or 'cuda', not {backend!r}")
        self._dtype, self._backend = np.dtype(dtype).type, backend
        self.sim = self._simulation(n_envs)
        self.action_space = spaces.Box(self.xi_min, self.xi_max, (1,), np.float32)
        n_probes = len(PROBE_X) * len(PROBE_Y)
        self.observation_space = spaces.Box(-np.inf, np.inf, (n_probes + 1,), np.float32)
        g = self.geometry
        axis_y = g.body.center[1]
        px, py = np.meshgrid(np.array(PROBE_X) * g.diameter + g.rear_x, np.array(PROBE_Y) * g.diameter + axis_y)
        self._probes = (np.rint(py.ravel()).astype(int), np.rint(px.ravel()).astype(int))
        self.control_interval = control_interval
        self.steps_per_control = round(control_interval * g.steps_per_time_unit)
        self._ramp_steps = round(ACTION_RAMP * g.steps_per_time_unit)
        self.max_steps = control_steps
        self.xi = np.zeros(n_envs)
        self.steps = np.zeros(n_envs, dtype=int)

    def _simulation(self, n_envs: int) -> Simulation:
        g = self.geometry
        return Simulation(
            g.flow(),
            g.tau,
            n_envs=n_envs,
            dtype=self._dtype,
            collision=g.collision,
            backend=self._backend,
        )

    def check_xi(self, value: float, name: str) -> float:
        value = float(value)
        if not np.isfinite(value) or not self.xi_min <= value <= self.xi_max:
            raise ValueError(f"{name} must be a finite number in [{self.xi_min}, {self.xi_max}], got {value}")
        return value

    def check_warmups(self, xi0: float | Sequence[float]) -> tuple[float, ...]:
        """The env's xi0, a rate or a non-empty list of them, as a tuple of warm-ups inside the action range."""
        if isinstance(xi0, str | bytes) or (isinstance(xi0, Sequence) and not xi0):
            raise ValueError(f"xi0 must be a number or a non-empty list of numbers, got {xi0!r}")
        return tuple(self.check_xi(value, "xi0") for value in (xi0 if isinstance(xi0, Sequence) else [xi0]))

    def episode_xi0(self, options: dict[str, Any], warmups: tuple[float, ...], rng: np.random.Generator) -> float:
        """The warm-up an episode starts from: the reset's xi0 option, else the env's one, else a draw of its list
        (only then is the generator used, so a single warm-up leaves the env's random stream as it was)."""
        if "xi0" in options:
            return options["xi0"]
        return warmups[0] if len(warmups) == 1 else float(warmups[rng.integers(len(warmups))])

    def spin_of(self, xi: float) -> float:
        """Angular velocity (lattice units, counter-clockwise > 0) for rotation rate xi; xi > 0 is clockwise."""
        return -xi * self.geometry.inflow / (2 * self.geometry.control.radius)

    # --- warm-up -------------------------------------------------------------------------------------------
    def warmup_key(self, xi0: float) -> str:
        return warmup_store.warmup_key(
            f"{self.geometry!r} xi0={xi0!r} {self.sim.dtype} end={WARMUP_END} spin_up={SPIN_UP}"
        )

    def warmup(self, xi0: float) -> SimulationState:
        key = self.warmup_key(xi0)
        return warmup_store.warmup(key, lambda: self._compute_warmup(xi0), self.sim.grid_shape, self.sim.dtype)

    def _compute_warmup(self, xi0: float) -> SimulationState:
        """On a simulation of one env (this batch's own when it has one env): the same for every batch size."""
        sim, g = (self.sim if self.sim.n_envs == 1 else self._simulation(1)), self.geometry
        sim.reset()
        sim.spin[:] = 0.0
        spin_up = round(SPIN_UP * g.steps_per_time_unit)
        total = round(WARMUP_END * g.steps_per_time_unit)
        chunk = round(0.1 * g.steps_per_time_unit)  # progress every 0.1 D/U (the first call holds the spin-up)
        with tqdm(total=total, desc=f"LBM warm-up (xi0 = {xi0:g})", unit="step", disable=None) as bar:
            sim.advance(spin_up, spin=np.array([[0.0, self.spin_of(xi0)]]), ramp_steps=spin_up)
            bar.update(spin_up)
            while (done := int(sim.time[0])) < total:
                sim.advance(min(chunk, total - done))
                bar.update(int(sim.time[0]) - done)
        return sim.state()

    # --- one env's episode ---------------------------------------------------------------------------------
    def reset(self, env: int, xi0: float) -> tuple[np.ndarray, dict[str, Any]]:
        xi0 = self.check_xi(xi0, "xi0")
        self.sim.load(env, self.warmup(xi0))
        self.sim.spin[env] = [0.0, self.spin_of(xi0)]
        self.xi[env], self.steps[env] = xi0, 0
        return self.observation(env), self.measure(env, None)

    def observation(self, env: int) -> np.ndarray:
        delta_rho = self.sim.probe_density(env, *self._probes)
        pressure = (delta_rho / 3) / (0.5 * self.geometry.inflow**2)
        return np.append(pressure, self.xi[env] / self.xi_max).astype(np.float32)

    def measure(self, env: int, forces: np.ndarray | None) -> dict[str, Any]:
        g = self.geometry
        scale = g.inflow**2 * g.diameter  # rho U^2 D with rho = 1
        if forces is None:  # at reset: no control step has been taken yet
            forces = np.zeros((2, 3))
        coefficients = forces[:, :2] / scale
        torque = forces[1, 2] / (scale * g.diameter)
        xi = float(self.xi[env])
        power = -forces[1, 2] * self.spin_of(xi) / (scale * g.inflow)
        return {
            "C_P": float(coefficients[:, 0].sum()),
            "C_P_body": float(coefficients[0, 0]),
            "C_P_control": float(coefficients[1, 0]),
            "forces": coefficients,
            "torque": float(torque),
            "control_power": float(power),
            "xi": xi,
            "time": float(self.sim.time[env] / g.steps_per_time_unit),
        }

    def target(self, action: np.ndarray) -> float:
        value = float(np.asarray(action, dtype=np.float64).reshape(-1)[0])
        if not np.isfinite(value):
            raise ValueError(f"action must be finite, got {value}")
        return float(np.clip(value, self.xi_min, self.xi_max))

    # --- a control step of every env -------------------------------------------------------------------------
    def advance(self, targets: dict[int, float]) -> np.ndarray:
        """Set each listed env's xi, then advance every env one control step in one solver call (an env not
        listed keeps its spin). The mean forces per env and body, (n_envs, 2, 3)."""
        for env, xi in targets.items():
            self.xi[env] = xi
        spin = np.array([[0.0, self.spin_of(float(xi))] for xi in self.xi])
        return self.sim.advance(self.steps_per_control, spin=spin, ramp_steps=self._ramp_steps)

    def finish(self, env: int, forces: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        self.steps[env] += 1
        info = self.measure(env, forces)
        if not np.isfinite(info["C_P"]):
            raise FloatingPointError(f"the flow diverged at tU/D = {info['time']:.2f} (xi = {info['xi']})")
        return self.observation(env), -abs(info["C_P"]), False, bool(self.steps[env] >= self.max_steps), info

    def image(self, env: int) -> np.ndarray:
        """Vorticity (in U/D, blue clockwise, red counter-clockwise, clipped at +-10) with the bodies in grey."""
        _, ux, uy = self.sim.macroscopic(env)  # that env's grid alone, not the whole batch's
        vorticity = (np.gradient(uy[0], axis=1) - np.gradient(ux[0], axis=0)) * self.geometry.steps_per_time_unit
        image = colormap_image(vorticity[::-1], -10.0, 10.0, "RdBu_r", min_size=0)
        image[self.sim.solid[::-1]] = (90, 90, 90)
        return image
