"""Two-relaxation-time (TRT) collision.

The symmetric part of each direction pair relaxes at omega+ = 1/tau (it sets the viscosity), the antisymmetric
part at omega- chosen through the "magic" parameter Lambda = (tau+ - 1/2)(tau- - 1/2). Lambda = 1/4 is the
most stable choice (Ginzburg; d'Humieres); it is what lets Re = 500 run on a D = 48 cylinder at tau ~ 0.51, where
BGK is at the edge of blowing up. Lambda = 3/16 puts halfway bounce-back walls exactly at mid-link.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .equilibrium import equilibrium, moments
from .lattice import OPPOSITE


@dataclass(frozen=True)
class TRT:
    tau: float
    magic: float = 0.25

    def __post_init__(self) -> None:
        if not self.tau > 0.5:
            raise ValueError(f"tau must exceed 1/2 (zero or negative viscosity otherwise), got {self.tau}")
        if not self.magic > 0:
            raise ValueError(f"the magic parameter must be positive, got {self.magic}")

    @property
    def omega_plus(self) -> float:
        return 1.0 / self.tau

    @property
    def omega_minus(self) -> float:
        return 1.0 / (0.5 + self.magic / (self.tau - 0.5))


@dataclass(frozen=True)
class Sponge:
    """Layers along the left and right edges where tau rises smoothly (quadratically) to `tau`: they absorb the
    pressure waves an impulsive start sends out, which at tau ~ 0.51 would otherwise bounce between the inlet and
    the body, steepen and blow the run up."""

    inlet_cells: int = 0
    outlet_cells: int = 0
    tau: float = 0.8
    block: int = 8  # tau is constant over blocks of this many columns (the kernels vectorise along a block)


def column_rates(trt: TRT, nx: int, sponge: Sponge | None, dtype: type) -> tuple[np.ndarray, np.ndarray]:
    """omega+ and omega- for each padded column 0..nx+1 (the fluid is 1..nx)."""
    tau = np.full(nx + 2, trt.tau)
    if sponge is not None:
        x = np.arange(nx + 2) - 1.0
        x = np.floor(x / sponge.block) * sponge.block + (sponge.block - 1) / 2  # block centres
        for width, depth in ((sponge.inlet_cells, -x), (sponge.outlet_cells, x - (nx - 1))):
            if width > 0:
                ramp = np.clip(1 + depth / width, 0.0, 1.0)
                tau = np.maximum(tau, trt.tau + (sponge.tau - trt.tau) * ramp**2)
    omega_plus = 1.0 / tau
    omega_minus = 1.0 / (0.5 + trt.magic / (tau - 0.5))
    return omega_plus.astype(dtype), omega_minus.astype(dtype)


def rate_segments(omega_plus: np.ndarray, omega_minus: np.ndarray) -> tuple[np.ndarray, ...]:
    """Runs of equal rates over the fluid columns 1..nx: (start, end, omega+, omega-) per run."""
    interior = np.arange(1, len(omega_plus) - 1)
    change = np.flatnonzero(
        (omega_plus[interior[1:]] != omega_plus[interior[:-1]])
        | (omega_minus[interior[1:]] != omega_minus[interior[:-1]])
    )
    start = np.r_[interior[0], interior[change + 1]].astype(np.int64)
    end = np.r_[start[1:], interior[-1] + 1].astype(np.int64)
    return start, end, omega_plus[start], omega_minus[start]


def collide(g: np.ndarray, omega_plus: np.ndarray, omega_minus: np.ndarray) -> np.ndarray:
    """Post-collision shifted distributions (directions on axis 0, x last); rates per column (or scalars). The
    numpy reference of the fused kernel."""
    delta_rho, ux, uy = moments(g)
    geq = equilibrium(delta_rho, ux, uy)
    dtype = g.dtype.type
    omega_p, omega_m = np.asarray(omega_plus, dtype=dtype), np.asarray(omega_minus, dtype=dtype)
    g_opp, geq_opp = g[OPPOSITE], geq[OPPOSITE]
    symmetric = dtype(0.5) * (g + g_opp) - dtype(0.5) * (geq + geq_opp)
    antisymmetric = dtype(0.5) * (g - g_opp) - dtype(0.5) * (geq - geq_opp)
    return g - omega_p * symmetric - omega_m * antisymmetric
