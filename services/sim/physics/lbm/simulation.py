"""A batch of identical LBM simulations (one flow set-up, one tau), advanced by the stepper of its backend
(steppers.py: the fused CPU kernels, the CUDA kernels or the numpy reference), chosen once. State per env: the
padded shifted distributions and the convective outlet's memory.

With backend="cuda" the state lives on the GPU between calls: `advance`, `probe_density`, `view`/`load` between
two CUDA simulations stay there; reading `g` or `outlet` brings the state to the host (and a write through them is
sent back before the next advance)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from . import kernel_collision, kernels
from .boundary import build_links
from .collision import TRT, Collision
from .equilibrium import equilibrium, moments
from .flows import Flow
from .sponge import column_rates, far_field, rate_segments, row_sigma
from .steppers import STEPPERS, Scheme

Backend = Literal["numba", "numpy", "cuda"]
BACKENDS = tuple(STEPPERS)


@dataclass
class SimulationState:
    """One env's state, detached from the batch (for caching warm-ups and resetting)."""

    g: np.ndarray
    outlet: np.ndarray
    time: int


class Simulation:
    def __init__(
        self,
        flow: Flow,
        tau: float,
        *,
        magic: float = 0.25,
        n_envs: int = 1,
        dtype: type = np.float32,
        backend: Backend = "numba",
        collision: Collision = "trt",
    ) -> None:
        if backend not in BACKENDS:
            raise ValueError(f"backend must be one of {', '.join(BACKENDS)}, not {backend!r}")
        if collision not in ("trt", "regularized"):
            raise ValueError(f"collision must be 'trt' or 'regularized', not {collision!r}")
        self.collision = collision
        if np.dtype(dtype) not in (np.dtype(np.float32), np.dtype(np.float64)):
            raise ValueError(f"dtype must be float32 or float64, not {np.dtype(dtype)}")
        if n_envs < 1:
            raise ValueError("n_envs must be >= 1")
        self.flow, self.trt, self.backend = flow, TRT(tau, magic), backend
        self.dtype = np.dtype(dtype)
        self.links = build_links(flow.bodies, flow.nx, flow.ny)
        self.n_envs = n_envs
        self._g = np.zeros((n_envs, 9, flow.ny + 2, flow.nx + 2), dtype=self.dtype)
        self._outlet = np.zeros((n_envs, 9, flow.ny), dtype=self.dtype)
        self.spin = np.zeros((n_envs, len(flow.bodies)))  # angular velocity of each body (counter-clockwise > 0)
        self.time = np.zeros(n_envs, dtype=np.int64)
        omega_p, omega_m, sigma_x = column_rates(self.trt, flow.nx, flow.sponge, self.dtype)
        rates = (omega_p, omega_m, sigma_x, row_sigma(flow.sponge, flow.ny).astype(self.dtype))
        regularized = collision == "regularized"
        self.scheme = Scheme(
            flow=flow,
            links=self.links,
            regularized=regularized,
            k=kernel_collision.constants(self.dtype, far_field(flow.sponge, self.dtype), regularized),
            rates=rates,
            kernel_rates=kernels.Rates(*rates, *rate_segments(omega_p, omega_m, sigma_x)),
            edges=kernels.Edges(
                x_edges=int(flow.x_edges),
                y_edges=int(flow.y_edges),
                inlet=flow.inlet_profile(),
                outlet_velocity=float(flow.outlet_velocity),
                wall_bottom=float(flow.wall_velocity[0]),
                wall_top=float(flow.wall_velocity[1]),
            ),
            kernel_links=kernels.LinkArrays(**{name: getattr(self.links, name) for name in kernels.LinkArrays._fields}),
        )
        self.stepper = STEPPERS[backend](self.scheme, self._g, self._outlet)
        self.reset()

    @property
    def grid_shape(self) -> tuple[int, ...]:
        """One env's padded populations: (9, ny + 2, nx + 2)."""
        return self._g.shape[1:]

    @property
    def g(self) -> np.ndarray:
        """The populations (n_envs, 9, ny + 2, nx + 2), on the host; writes to it take effect."""
        self.stepper.to_host()
        self.stepper.host_changed()
        return self._g

    @property
    def outlet(self) -> np.ndarray:
        self.stepper.to_host()
        self.stepper.host_changed()
        return self._outlet

    @property
    def state_on_device(self) -> bool:
        """Whether the newest state is on the GPU only (the cuda backend, after an advance and before a host read)."""
        return self.stepper.device_view(0) is not None

    @property
    def solid(self) -> np.ndarray:
        mask = np.zeros((self.flow.ny, self.flow.nx), dtype=bool)
        mask[self.links.solid_y, self.links.solid_x] = True
        return mask

    def initial_state(self) -> SimulationState:
        ny, nx = self.flow.ny, self.flow.nx
        ux, uy = self.flow.initial_velocity or (np.zeros((ny, nx)), np.zeros((ny, nx)))
        g = np.zeros((9, ny + 2, nx + 2), dtype=self.dtype)
        g[:, 1:-1, 1:-1] = equilibrium(np.zeros((ny, nx)), ux, uy)
        g[:, self.links.solid_y + 1, self.links.solid_x + 1] = 0
        return SimulationState(g=g, outlet=g[:, 1:-1, nx].copy(), time=0)

    def reset(self, env: int | None = None) -> None:
        initial = self.initial_state()
        for e in range(self.n_envs) if env is None else (env,):
            self.load(e, initial)

    def state(self, env: int = 0) -> SimulationState:
        """A copy of one env's state, on the host."""
        self.stepper.to_host()
        return SimulationState(g=self._g[env].copy(), outlet=self._outlet[env].copy(), time=int(self.time[env]))

    def view(self, env: int = 0) -> SimulationState:
        """Like `state`, without the copy: valid until this simulation advances (for handing state to `load`).
        On the cuda backend, while the device holds the newest state, its arrays are device arrays."""
        g, outlet = self.stepper.device_view(env) or (self._g[env], self._outlet[env])
        return SimulationState(g=g, outlet=outlet, time=int(self.time[env]))

    def load(self, env: int, state: SimulationState) -> None:
        if tuple(state.g.shape) != self._g.shape[1:]:
            raise ValueError(f"state of shape {state.g.shape} does not fit this grid {self._g.shape[1:]}")
        if not self.stepper.load_on_device(env, state.g, state.outlet):
            self.stepper.to_host()
            self._g[env] = state.g
            self._outlet[env] = state.outlet
            self.stepper.host_changed()
        self.time[env] = state.time

    def probe_density(self, env: int, rows: np.ndarray, columns: np.ndarray) -> np.ndarray:
        """delta_rho (float64) at fluid nodes (rows[i], columns[i]), without bringing the grid to the host."""
        return self.stepper.probe_density(env, rows, columns)

    def advance(self, n_steps: int, spin: np.ndarray | None = None, ramp_steps: int = 0) -> np.ndarray:
        """Advance every env by n_steps; returns the mean over the steps of (F_x, F_y, torque) on each body, shape
        (n_envs, n_bodies, 3), in lattice units (force per unit depth). `spin` (n_envs, n_bodies), if given, is the
        bodies' new angular velocity, reached linearly over the first ramp_steps."""
        if n_steps < 1:
            raise ValueError("n_steps must be >= 1")
        start = self.spin.copy()
        target = start if spin is None else np.broadcast_to(np.asarray(spin, dtype=np.float64), start.shape).copy()
        forces = self.stepper.advance(n_steps, start, target, ramp_steps)
        self.spin[:] = target
        self.time += n_steps
        return forces

    def macroscopic(self, env: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(delta_rho, u_x, u_y) on the fluid grid, each (n_envs, ny, nx), in float64; with `env`, of that env
        alone, each (1, ny, nx)."""
        self.stepper.to_host()
        envs = slice(None) if env is None else slice(env, env + 1)
        delta_rho, ux, uy = moments(np.moveaxis(self._g[envs, :, 1:-1, 1:-1], 1, 0).astype(np.float64))
        return delta_rho, ux, uy
