"""How a Simulation advances its batch: one stepper per backend, chosen once when the Simulation is built.

- `NumpyStepper`: the numpy reference (numpy_step.py), env by env and step by step: the scheme's definition.
- `NumbaStepper`: the fused CPU kernels (kernels.py), one env per thread.
- `CudaStepper`: the CUDA kernels (cuda.py). The state stays on the device between calls; the host arrays are
  brought up to date only when they are read, and sent back before the next advance when they were written.

Every stepper shares the Simulation's host arrays (g, outlet) and keeps them coherent with wherever it computes:
`to_host()` before they are read, `host_changed()` after they are written.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import kernels, numpy_step
from .boundary import Links
from .flows import Flow


@dataclass(frozen=True)
class Scheme:
    """What a stepper needs besides the state; built once per Simulation."""

    flow: Flow
    links: Links
    regularized: bool
    k: np.ndarray  # kernel_collision.constants
    rates: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]  # omega+, omega-, sigma per column; sigma per row
    kernel_rates: kernels.Rates
    edges: kernels.Edges
    kernel_links: kernels.LinkArrays


class HostStepper:
    """A stepper whose state lives in the host arrays alone (numpy and numba)."""

    def __init__(self, scheme: Scheme, g: np.ndarray, outlet: np.ndarray) -> None:
        self.scheme, self.g, self.outlet = scheme, g, outlet

    def to_host(self) -> None:
        """Make the host arrays hold the newest state."""

    def host_changed(self) -> None:
        """The host arrays were written: compute from them next."""

    def device_view(self, env: int) -> tuple[Any, Any] | None:
        """(g, outlet) of one env as device arrays, while the device holds the newest state; else None."""
        return None

    def load_on_device(self, env: int, g: Any, outlet: Any) -> bool:
        """Copy device arrays into env's slot without the host; False where this stepper has no device."""
        return False

    def probe_density(self, env: int, rows: np.ndarray, columns: np.ndarray) -> np.ndarray:
        return self.g[env][:, rows + 1, columns + 1].sum(axis=0, dtype=np.float64)

    def advance(self, n_steps: int, spin_from: np.ndarray, spin_to: np.ndarray, ramp_steps: int) -> np.ndarray:
        """Advance every env by n_steps, the bodies' spin ramped from spin_from to spin_to (n_envs, n_bodies) over
        ramp_steps; the mean over the steps of (F_x, F_y, torque) per body, (n_envs, n_bodies, 3)."""
        raise NotImplementedError


class NumpyStepper(HostStepper):
    def advance(self, n_steps: int, spin_from: np.ndarray, spin_to: np.ndarray, ramp_steps: int) -> np.ndarray:
        s = self.scheme
        forces = np.zeros((*spin_from.shape, 3))
        spin = np.empty(spin_from.shape[1])
        for e in range(len(self.g)):
            for step in range(n_steps):
                kernels.spin_at(spin_from[e], spin_to[e], kernels.ramp_blend(step, ramp_steps), spin)
                self.g[e], step_forces = numpy_step.step(
                    self.g[e], self.outlet[e], s.flow, s.links, s.rates, spin, regularized=s.regularized
                )
                forces[e] += step_forces
        return forces / n_steps


class NumbaStepper(HostStepper):
    def __init__(self, scheme: Scheme, g: np.ndarray, outlet: np.ndarray) -> None:
        super().__init__(scheme, g, outlet)
        self.tmp = np.zeros_like(g)  # the kernels stream from one grid into the other

    def advance(self, n_steps: int, spin_from: np.ndarray, spin_to: np.ndarray, ramp_steps: int) -> np.ndarray:
        s = self.scheme
        forces = np.zeros((*spin_from.shape, 3))
        kernels.advance(
            self.g,
            self.tmp,
            self.outlet,
            n_steps,
            s.k,
            s.kernel_rates,
            s.edges,
            s.kernel_links,
            spin_from,
            spin_to,
            ramp_steps,
            forces,
        )
        return forces


class CudaStepper(HostStepper):
    def __init__(self, scheme: Scheme, g: np.ndarray, outlet: np.ndarray) -> None:
        from . import cuda

        if not cuda.available():
            raise RuntimeError(
                "backend='cuda' needs a CUDA GPU with numba-cuda (or NUMBA_ENABLE_CUDASIM=1, the simulator)"
            )
        super().__init__(scheme, g, outlet)
        self._cuda = cuda
        self._device: Any = None  # cuda.DeviceState, built on the first advance
        self._host_stale = False  # the device holds newer populations than the host arrays
        self._device_stale = True  # the host arrays hold newer populations than the device

    def to_host(self) -> None:
        if self._host_stale:
            self._device.download(self.g, self.outlet)
            self._host_stale = False

    def host_changed(self) -> None:
        self._device_stale = True

    def _to_device(self) -> Any:
        s = self.scheme
        if self._device is None:
            self._device = self._cuda.DeviceState(self.g, self.outlet, s.k, s.rates, s.edges, s.kernel_links)
        elif self._device_stale:
            self._device.upload(self.g, self.outlet)
        self._device_stale = False
        return self._device

    def device_view(self, env: int) -> tuple[Any, Any] | None:
        return (self._device.g[env], self._device.outlet[env]) if self._host_stale else None

    def load_on_device(self, env: int, g: Any, outlet: Any) -> bool:
        if not hasattr(g, "copy_to_host"):  # host arrays go in through the host
            return False
        device = self._to_device()
        device.g[env].copy_to_device(g)
        device.outlet[env].copy_to_device(outlet)
        self._host_stale = True
        return True

    def probe_density(self, env: int, rows: np.ndarray, columns: np.ndarray) -> np.ndarray:
        if self._host_stale:
            return self._device.probe_density(env, rows, columns)
        return super().probe_density(env, rows, columns)

    def advance(self, n_steps: int, spin_from: np.ndarray, spin_to: np.ndarray, ramp_steps: int) -> np.ndarray:
        forces = self._to_device().advance(n_steps, spin_from, spin_to, ramp_steps)
        self._host_stale = True
        return forces


STEPPERS: dict[str, type[HostStepper]] = {"numba": NumbaStepper, "numpy": NumpyStepper, "cuda": CudaStepper}
