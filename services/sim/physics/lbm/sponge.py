"""Absorbing layers: where the domain's edges would reflect sound, tau rises and the populations relax towards
the far-field equilibrium.

An impulsive start sends pressure waves out from the bodies; the velocity inlet, the pressure outlet and the
free-slip walls reflect them, and at tau ~ 0.51 almost nothing damps them: they bounce around the box and swing the
drag by several times its mean. Raising the viscosity alone damps long waves far too slowly (rate nu k^2), so the
layers also relax every population towards the far-field equilibrium f_eq(rho = 1, u = (U, 0)) at a rate sigma
that grows smoothly (quadratically) into the layer (Israeli & Orszag 1981's absorbing layer, as in LBM practice).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import DTypeLike

from .collision import TRT
from .equilibrium import equilibrium


@dataclass(frozen=True)
class Sponge:
    inlet_cells: int = 0  # layer widths along the left, right, and bottom and top edges
    outlet_cells: int = 0
    lateral_cells: int = 0
    tau: float = 0.6  # tau reached at the left and right edges
    strength: float = 0.0  # sigma reached at every edge: relaxation towards the far field per step
    far_velocity: float = 0.0  # u_x of the far field
    block: int = 8  # along x, tau and sigma are constant over blocks of this many columns (the kernels vectorise
    # along a block)


def _ramp(position: np.ndarray, start: float, width: int) -> np.ndarray:
    """0 before `start`, rising quadratically to 1 over `width` cells beyond it."""
    if width <= 0:
        return np.zeros_like(position)
    return np.clip((position - start) / width, 0.0, 1.0) ** 2


def column_profiles(sponge: Sponge | None, nx: int) -> tuple[np.ndarray, np.ndarray]:
    """(layer depth 0..1 as it sets tau, sigma) per padded column 0..nx+1, stepped in blocks."""
    if sponge is None:
        return np.zeros(nx + 2), np.zeros(nx + 2)
    x = np.arange(nx + 2) - 1.0
    x = np.floor(x / sponge.block) * sponge.block + (sponge.block - 1) / 2  # block centres
    depth = np.maximum(
        _ramp(-x, -sponge.inlet_cells, sponge.inlet_cells), _ramp(x, nx - 1 - sponge.outlet_cells, sponge.outlet_cells)
    )
    return depth, sponge.strength * depth


def row_sigma(sponge: Sponge | None, ny: int) -> np.ndarray:
    """sigma per padded row 0..ny+1 (layers along the bottom and top)."""
    if sponge is None or sponge.lateral_cells <= 0:
        return np.zeros(ny + 2)
    y = np.arange(ny + 2) - 1.0
    depth = np.maximum(
        _ramp(-y, -sponge.lateral_cells, sponge.lateral_cells),
        _ramp(y, ny - 1 - sponge.lateral_cells, sponge.lateral_cells),
    )
    return sponge.strength * depth


def column_rates(
    trt: TRT, nx: int, sponge: Sponge | None, dtype: DTypeLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """omega+, omega- and sigma for each padded column 0..nx+1 (the fluid is 1..nx)."""
    depth, sigma = column_profiles(sponge, nx)
    tau = trt.tau + (0.0 if sponge is None else max(sponge.tau - trt.tau, 0.0)) * depth
    omega_plus = 1.0 / tau
    omega_minus = 1.0 / (0.5 + trt.magic / (tau - 0.5))
    return omega_plus.astype(dtype), omega_minus.astype(dtype), sigma.astype(dtype)


def rate_segments(*per_column: np.ndarray) -> tuple[np.ndarray, ...]:
    """Runs of columns (over the fluid, 1..nx) where every per-column array is constant: (start, end, then each
    array's value on the run)."""
    interior = np.arange(1, len(per_column[0]) - 1)
    change = np.zeros(len(interior) - 1, dtype=bool)
    for values in per_column:
        change |= values[interior[1:]] != values[interior[:-1]]
    start = np.r_[interior[0], interior[1:][change]].astype(np.int64)
    end = np.r_[start[1:], interior[-1] + 1].astype(np.int64)
    return (start, end, *(values[start] for values in per_column))


def far_field(sponge: Sponge | None, dtype: DTypeLike) -> np.ndarray:
    """The 9 shifted equilibrium populations the layers relax to."""
    velocity = 0.0 if sponge is None else sponge.far_velocity
    return equilibrium(np.zeros(1), np.full(1, velocity), np.zeros(1))[:, 0].astype(dtype)
