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
