"""Collision: two-relaxation-time (TRT), and the regularized variant for where TRT runs out of stability.

The symmetric part of each direction pair relaxes at omega+ = 1/tau (it sets the viscosity), the antisymmetric
part at omega- chosen through the "magic" parameter Lambda = (tau+ - 1/2)(tau- - 1/2). Lambda = 1/4 is the
most stable choice (Ginzburg; d'Humieres); it is what lets Re = 500 run on a D = 48 cylinder at tau ~ 0.51, where
BGK is at the edge of blowing up. Lambda = 3/16 puts halfway bounce-back walls exactly at mid-link.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from .equilibrium import equilibrium, moments
from .lattice import CS2, CX, CY, OPPOSITE, W

Collision = Literal["trt", "regularized"]  # the two schemes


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


def collide(g: np.ndarray, omega_plus: np.ndarray, omega_minus: np.ndarray, *, regularized: bool = False) -> np.ndarray:
    """Post-collision shifted distributions (directions on axis 0, x last); rates per column (or scalars). The
    numpy reference of the fused kernel.

    regularized: instead of TRT, the regularized collision (Latt & Chopard 2006): f = f_eq + (1 - omega+) f_neq^(2),
    where f_neq^(2)_i = w_i / (2 c_s^4) Q_i : Pi_neq is the non-equilibrium part's projection on the second-order
    Hermite polynomial Q_i = c_i c_i - c_s^2 I, and Pi_neq = sum_i f_neq_i c_i c_i. It keeps the viscous stress and
    drops the higher-order ghost moments that, near tau = 1/2, TRT leaves barely damped (omega- here is unused)."""
    delta_rho, ux, uy = moments(g)
    geq = equilibrium(delta_rho, ux, uy)
    dtype = g.dtype.type
    if regularized:
        neq = g - geq
        cx, cy = CX.astype(dtype), CY.astype(dtype)
        pxx, pyy, pxy = (np.tensordot(c, neq, axes=1) for c in (cx * cx, cy * cy, cx * cy))
        third = dtype(CS2)
        projection = np.stack(
            [
                W[i] * 4.5 * ((cx[i] ** 2 - third) * pxx + (cy[i] ** 2 - third) * pyy + 2 * cx[i] * cy[i] * pxy)
                for i in range(9)
            ]
        ).astype(dtype)
        return geq + (dtype(1) - np.asarray(omega_plus, dtype=dtype)) * projection
    omega_p, omega_m = np.asarray(omega_plus, dtype=dtype), np.asarray(omega_minus, dtype=dtype)
    g_opp, geq_opp = g[OPPOSITE], geq[OPPOSITE]
    symmetric = dtype(0.5) * (g + g_opp) - dtype(0.5) * (geq + geq_opp)
    antisymmetric = dtype(0.5) * (g - g_opp) - dtype(0.5) * (geq - geq_opp)
    return g - omega_p * symmetric - omega_m * antisymmetric
