"""The D2Q9 lattice: velocities, weights, and the direction tables the boundary rules need.

Distributions are stored *shifted*: g_i = f_i - w_i, so a fluid at rest with unit density is all zeros. Near
tau = 1/2 the non-equilibrium part of f_i is tiny next to w_i; storing g keeps those digits in float32.
"""

from __future__ import annotations

import numpy as np

# Direction order: rest, E, N, W, S, NE, NW, SW, SE (lettuce/Krueger order).
C = np.array([[0, 0], [1, 0], [0, 1], [-1, 0], [0, -1], [1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=np.int64)
CX = C[:, 0].copy()
CY = C[:, 1].copy()
W = np.array([4 / 9, 1 / 9, 1 / 9, 1 / 9, 1 / 9, 1 / 36, 1 / 36, 1 / 36, 1 / 36])
Q = 9
CS2 = 1.0 / 3.0  # squared lattice speed of sound

OPPOSITE = np.array([0, 3, 4, 1, 2, 7, 8, 5, 6], dtype=np.int64)
MIRROR_Y = np.array([0, 1, 4, 3, 2, 8, 7, 6, 5], dtype=np.int64)  # c_y -> -c_y (free-slip walls along x)


def viscosity_from_tau(tau: float) -> float:
    """Kinematic viscosity in lattice units (dx = dt = 1)."""
    return (tau - 0.5) * CS2


def tau_from_viscosity(nu: float) -> float:
    return nu / CS2 + 0.5
