"""The per-node collision of the fused kernels (kernels.py, and cuda.py's device copies): the constants vector `k`
every kernel reads its numbers from, in the grid's float type, and one node's TRT or regularized collision.

Every constant comes in through `k`, so float32 grids compute in float32 (Python literals would promote them to
float64 and halve the SIMD width); error_model="numpy" keeps a zero-division branch out of the loop, which would
stop LLVM vectorising it.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from .lattice import CX, CY, W

# The constants vector `k`, in order: (name, length, value). None marks a value each Simulation supplies (see
# `constants`). The K_* offsets the kernels index by are read off this one table.
K_LAYOUT: tuple[tuple[str, int, object], ...] = (
    ("one", 1, 1.0),
    ("three", 1, 3.0),
    ("c45", 1, 4.5),
    ("c15", 1, 1.5),
    ("half", 1, 0.5),
    ("w", 9, W),  # the weights
    ("cx", 9, CX),  # the velocities, as floats
    ("cy", 9, CY),
    ("far", 9, None),  # the far-field equilibrium the absorbing layers relax to
    ("regularized", 1, None),  # 1: regularized collision (see collision.py), 0: TRT
    ("sixth", 1, 1 / 6),  # the regularized projection's coefficients
    ("twelfth", 1, 1 / 12),
    ("quarter", 1, 0.25),
)
K_OFFSET = {name: sum(length for _, length, _ in K_LAYOUT[:i]) for i, (name, _, _) in enumerate(K_LAYOUT)}
K_SIZE = sum(length for _, length, _ in K_LAYOUT)
K_ONE, K_THREE, K_C45, K_C15, K_HALF = (K_OFFSET[name] for name in ("one", "three", "c45", "c15", "half"))
K_W, K_CX, K_CY, K_FAR = (K_OFFSET[name] for name in ("w", "cx", "cy", "far"))
K_REGULARIZED, K_SIXTH, K_TWELFTH, K_QUARTER = (
    K_OFFSET[name] for name in ("regularized", "sixth", "twelfth", "quarter")
)


class Scalars(NamedTuple):
    """The collision's constants, in the grid's float type (see `scalars`)."""

    one: float
    three: float
    c45: float
    c15: float
    half: float
    w0: float
    w1: float
    w5: float
    regularized: float
    sixth: float
    twelfth: float
    quarter: float


def constants(dtype: np.dtype, far_field: np.ndarray, regularized: bool = False) -> np.ndarray:
    """`k` in the grid's float type, laid out by K_LAYOUT."""
    supplied = {"far": far_field, "regularized": float(regularized)}
    k = np.zeros(K_SIZE, dtype=dtype)
    for name, length, value in K_LAYOUT:
        k[K_OFFSET[name] : K_OFFSET[name] + length] = supplied[name] if value is None else value
    return k


@numba.njit(inline="always", error_model="numpy")
def ramp_blend(step, ramp_steps):
    """How far a change of spin has come after lattice step `step` (from 0) of a ramp over ramp_steps: linearly to
    1, then 1. Bodies change speed gradually because a sudden jump sends out pressure waves."""
    return min(1.0, (step + 1) / max(ramp_steps, 1))


@numba.njit(inline="always", error_model="numpy")
def spin_at(spin_from, spin_to, blend, out):
    """Each body's angular velocity `blend` of the way from spin_from to spin_to, into out."""
    for b in range(len(out)):
        out[b] = spin_from[b] + (spin_to[b] - spin_from[b]) * blend


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def scalars(k):
    """The collision's constants as scalars: values the loop can keep in registers (LLVM must reload array
    elements after every store, since the output grid might alias `k`)."""
    return Scalars(
        k[K_ONE],
        k[K_THREE],
        k[K_C45],
        k[K_C15],
        k[K_HALF],
        k[K_W],
        k[K_W + 1],
        k[K_W + 5],
        k[K_REGULARIZED],
        k[K_SIXTH],
        k[K_TWELFTH],
        k[K_QUARTER],
    )


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def equilibrium_parts(w, cu, base, rho, s):
    """Symmetric and antisymmetric parts of the shifted equilibria of one pair of opposite directions."""
    return w * (base + rho * s.c45 * cu * cu), w * rho * s.three * cu


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def relax_pair(gi, gj, w, cu, base, rho, s, omega_p, omega_m):
    """TRT on one pair of opposite directions: symmetric part at omega+, antisymmetric at omega-."""
    eq_sym, eq_anti = equilibrium_parts(w, cu, base, rho, s)
    d_sym = omega_p * (s.half * (gi + gj) - eq_sym)
    d_anti = omega_m * (s.half * (gi - gj) - eq_anti)
    return gi - d_sym - d_anti, gj - d_sym + d_anti


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def equilibrium_pair(w, cu, base, rho, s):
    """Shifted equilibria of one pair of opposite directions."""
    eq_sym, eq_anti = equilibrium_parts(w, cu, base, rho, s)
    return eq_sym + eq_anti, eq_sym - eq_anti


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def regularized_collision(g0, g1, g2, g3, g4, g5, g6, g7, g8, ux, uy, base, rho, s, omega_p):
    """Regularized collision (see collision.py): equilibrium plus the non-equilibrium part's second-order Hermite
    projection, relaxed at omega+; the odd (ghost) non-equilibrium moments are dropped."""
    one, w0, w1, w5 = s.one, s.w0, s.w1, s.w5
    sixth, twelfth, quarter = s.sixth, s.twelfth, s.quarter
    e0 = w0 * base
    e1, e3 = equilibrium_pair(w1, ux, base, rho, s)
    e2, e4 = equilibrium_pair(w1, uy, base, rho, s)
    e5, e7 = equilibrium_pair(w5, ux + uy, base, rho, s)
    e6, e8 = equilibrium_pair(w5, uy - ux, base, rho, s)
    n5, n6, n7, n8 = g5 - e5, g6 - e6, g7 - e7, g8 - e8
    diagonal = n5 + n6 + n7 + n8
    pxx = g1 - e1 + g3 - e3 + diagonal
    pyy = g2 - e2 + g4 - e4 + diagonal
    pxy = n5 - n6 + n7 - n8
    keep = one - omega_p
    trace = pxx + pyy
    third = sixth + sixth  # sums, not integer literals: those would promote float32 to float64
    a1 = keep * (third * pxx - sixth * pyy)
    a2 = keep * (third * pyy - sixth * pxx)
    a5 = keep * (twelfth * trace + quarter * pxy)
    a6 = keep * (twelfth * trace - quarter * pxy)
    a0 = -(keep * (third + third) * trace)
    return e0 + a0, e1 + a1, e2 + a2, e3 + a1, e4 + a2, e5 + a5, e6 + a6, e7 + a5, e8 + a6


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def collide(g0, g1, g2, g3, g4, g5, g6, g7, g8, s, omega_p, omega_m, regularized):
    """TRT (or, if `regularized`, the regularized collision) on one node's shifted populations (see collision.py);
    s = scalars(k)."""
    one, c15, w0, w1, w5 = s.one, s.c15, s.w0, s.w1, s.w5
    drho = g0 + g1 + g2 + g3 + g4 + g5 + g6 + g7 + g8
    rho = one + drho
    inv = one / rho
    ux = (g1 - g3 + g5 - g6 - g7 + g8) * inv
    uy = (g2 - g4 + g5 + g6 - g7 - g8) * inv
    base = drho - rho * c15 * (ux * ux + uy * uy)
    if regularized:
        return regularized_collision(g0, g1, g2, g3, g4, g5, g6, g7, g8, ux, uy, base, rho, s, omega_p)
    r0 = g0 - omega_p * (g0 - w0 * base)
    r1, r3 = relax_pair(g1, g3, w1, ux, base, rho, s, omega_p, omega_m)
    r2, r4 = relax_pair(g2, g4, w1, uy, base, rho, s, omega_p, omega_m)
    r5, r7 = relax_pair(g5, g7, w5, ux + uy, base, rho, s, omega_p, omega_m)
    r6, r8 = relax_pair(g6, g8, w5, uy - ux, base, rho, s, omega_p, omega_m)
    return r0, r1, r2, r3, r4, r5, r6, r7, r8
