"""Second-order equilibrium and moments, in the shifted form g = f - w (numpy; the kernels inline the same)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .lattice import CX, CY, W


def equilibrium(delta_rho: ArrayLike, ux: ArrayLike, uy: ArrayLike) -> np.ndarray:
    """g_eq_i = f_eq_i - w_i = w_i [delta_rho + rho (3 c.u + 4.5 (c.u)^2 - 1.5 u^2)]; shape (9, *field shape)."""
    delta_rho, ux, uy = np.broadcast_arrays(*(np.asarray(a) for a in (delta_rho, ux, uy)))
    dtype = np.result_type(delta_rho, ux, uy)
    rho = 1 + delta_rho
    usq = 1.5 * (ux * ux + uy * uy)
    out = np.empty((9, *delta_rho.shape), dtype=dtype)
    for i in range(9):
        cu = CX[i] * ux + CY[i] * uy
        out[i] = W[i] * (delta_rho + rho * (3 * cu + 4.5 * cu * cu - usq))
    return out


def moments(g: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(delta_rho, ux, uy) of shifted distributions g with directions on axis 0."""
    delta_rho = g.sum(axis=0)
    rho = 1 + delta_rho
    jx = np.tensordot(CX.astype(g.dtype), g, axes=1)
    jy = np.tensordot(CY.astype(g.dtype), g, axes=1)
    return delta_rho, jx / rho, jy / rho
