"""Fused numba kernels: one pass streams (pull), collides (TRT) and writes each node; a small second pass redoes
the nodes next to bodies with interpolated bounce-back and sums their momentum exchange.

Arrays are padded by one ghost layer: g[q, y, x] with the fluid in [1, ny] x [1, nx]. The kernels are generic in
the float type: every constant comes in through `k` (in the array's dtype), so float32 grids compute in float32
(Python literals would promote them to float64 and halve the SIMD width). error_model="numpy" matters as much:
Python's division semantics add a zero-division branch per node, and that branch alone stops LLVM vectorising the
loop (5x slower).
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from .boundary import XEdges, YEdges

# the constants vector's offsets and one node's collision, which the kernels below call
from .kernel_collision import (
    K_CX,
    K_CY,
    K_FAR,
    K_REGULARIZED,
    K_W,
    collide,
    equilibrium_pair,
    equilibrium_parts,
    ramp_blend,
    regularized_collision,
    relax_pair,
    scalars,
    spin_at,
)
from .lattice import CX, CY, MIRROR_Y, OPPOSITE, W

# edge kinds as plain ints for numba (the CHANNEL and WALL cases are the `else` branches)
_X_PERIODIC, _X_WALL = int(XEdges.PERIODIC), int(XEdges.WALL)
_Y_PERIODIC, _Y_FREE_SLIP = int(YEdges.PERIODIC), int(YEdges.FREE_SLIP)
_CX, _CY, _OPP, _MIRROR_Y, _W = CX, CY, OPPOSITE, MIRROR_Y, W  # module globals: numba freezes them as constants


class Rates(NamedTuple):
    """Relaxation per padded column (omega+, omega-, the absorbing layers' sigma) and row (sigma), then the
    segments of columns with equal values that the bulk pass loops over (sponge.rate_segments)."""

    omega_p: np.ndarray
    omega_m: np.ndarray
    sigma_x: np.ndarray
    sigma_y: np.ndarray
    seg_start: np.ndarray
    seg_end: np.ndarray
    seg_omega_p: np.ndarray
    seg_omega_m: np.ndarray
    seg_sigma: np.ndarray


class Edges(NamedTuple):
    x_edges: int  # XEdges as an int
    y_edges: int  # YEdges as an int
    inlet: np.ndarray  # inflow u_x per row (CHANNEL)
    outlet_velocity: float
    wall_bottom: float  # WALL y edges: the walls' speeds along x
    wall_top: float


class LinkArrays(NamedTuple):
    """boundary.Links as plain arrays, for the kernels."""

    node_y: np.ndarray
    node_x: np.ndarray
    start: np.ndarray
    direction: np.ndarray
    q: np.ndarray
    body: np.ndarray
    arm_x: np.ndarray
    arm_y: np.ndarray
    far_fluid: np.ndarray
    solid_y: np.ndarray
    solid_x: np.ndarray


@numba.njit(fastmath=True, error_model="numpy", cache=True)
def stream_collide(src, dst, k, sigma_y, seg_start, seg_end, seg_omega_p, seg_omega_m, seg_sigma):
    """Bulk pass. The collision is chosen here, once per pass: each inlined copy of the loop then holds one
    collision with a constant flag. A branch per node, even a loop-invariant one, stopped vectorisation and cost
    the TRT pass a third of its speed (bench/lbm.py)."""
    if k[K_REGULARIZED] != 0:
        _bulk_loop(src, dst, k, sigma_y, seg_start, seg_end, seg_omega_p, seg_omega_m, seg_sigma, True)
    else:
        _bulk_loop(src, dst, k, sigma_y, seg_start, seg_end, seg_omega_p, seg_omega_m, seg_sigma, False)


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def _bulk_loop(src, dst, k, sigma_y, seg_start, seg_end, seg_omega_p, seg_omega_m, seg_sigma, regularized):
    """Stream and collide every fluid node. The relaxation rates are constant on each segment of columns (sponge
    layers step them in blocks): loaded once per segment they stay scalars, and the inner loop vectorises (a
    per-column rate array read inside the loop does not). sigma (absorbing layers) is the larger of the segment's
    and the row's."""
    ny = src.shape[1] - 2
    s = scalars(k)
    one = np.uint64(1)  # unsigned indices: numba skips the negative-index wraparound branch that blocks SIMD
    e0, e1, e2, e3, e4 = k[K_FAR], k[K_FAR + 1], k[K_FAR + 2], k[K_FAR + 3], k[K_FAR + 4]
    e5, e6, e7, e8 = k[K_FAR + 5], k[K_FAR + 6], k[K_FAR + 7], k[K_FAR + 8]
    for y in range(one, ny + one):
        row_sigma = sigma_y[y]
        for segment in range(len(seg_start)):
            omega_p, omega_m = seg_omega_p[segment], seg_omega_m[segment]
            sigma = max(seg_sigma[segment], row_sigma)
            for x in range(np.uint64(seg_start[segment]), np.uint64(seg_end[segment])):
                r0, r1, r2, r3, r4, r5, r6, r7, r8 = collide(
                    src[0, y, x],
                    src[1, y, x - one],
                    src[2, y - one, x],
                    src[3, y, x + one],
                    src[4, y + one, x],
                    src[5, y - one, x - one],
                    src[6, y - one, x + one],
                    src[7, y + one, x + one],
                    src[8, y + one, x - one],
                    s,
                    omega_p,
                    omega_m,
                    regularized,
                )
                # explicit stores (a loop over the result tuple would index it dynamically and stop vectorisation),
                # each relaxed towards the far field by sigma (zero outside the absorbing layers)
                dst[0, y, x] = r0 - sigma * (r0 - e0)
                dst[1, y, x] = r1 - sigma * (r1 - e1)
                dst[2, y, x] = r2 - sigma * (r2 - e2)
                dst[3, y, x] = r3 - sigma * (r3 - e3)
                dst[4, y, x] = r4 - sigma * (r4 - e4)
                dst[5, y, x] = r5 - sigma * (r5 - e5)
                dst[6, y, x] = r6 - sigma * (r6 - e6)
                dst[7, y, x] = r7 - sigma * (r7 - e7)
                dst[8, y, x] = r8 - sigma * (r8 - e8)


@numba.njit(fastmath=True, error_model="numpy", cache=True)
def node_moments(populations):
    """(delta_rho, u_x, u_y) of one node's 9 shifted populations, in float64."""
    drho = numba.float64(0.0)
    jx = numba.float64(0.0)
    jy = numba.float64(0.0)
    for i in range(9):
        drho += populations[i]
        jx += _CX[i] * populations[i]
        jy += _CY[i] * populations[i]
    return drho, jx / (1.0 + drho), jy / (1.0 + drho)


@numba.njit(fastmath=True, error_model="numpy", cache=True)
def equilibrium_i(i, drho, ux, uy):
    cu = _CX[i] * ux + _CY[i] * uy
    return _W[i] * (drho + (1.0 + drho) * (3.0 * cu + 4.5 * cu * cu - 1.5 * (ux * ux + uy * uy)))


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def x_edge_row(g, outlet, y, x_edges, inlet, outlet_velocity):
    """Row y's left and right ghost values (post-collision populations, like the rest of the grid)."""
    nx = g.shape[2] - 2
    if x_edges == _X_PERIODIC:
        for i in range(9):
            g[i, y, 0] = g[i, y, nx]
            g[i, y, nx + 1] = g[i, y, 1]
    elif x_edges == _X_WALL:
        ny = g.shape[1] - 2
        for i in range(9):
            if _CX[i] == 1 and 1 <= y + _CY[i] <= ny:
                g[i, y, 0] = g[_OPP[i], y + _CY[i], 1]
            elif _CX[i] == -1 and 1 <= y + _CY[i] <= ny:
                g[i, y, nx + 1] = g[_OPP[i], y + _CY[i], nx]
    else:  # channel: non-equilibrium extrapolation at the inlet, implicit convective outlet
        drho, ux, uy = node_moments(g[:, y, 1])
        for i in range(9):
            g[i, y, 0] = g[i, y, 1] + equilibrium_i(i, drho, inlet[y - 1], 0.0) - equilibrium_i(i, drho, ux, uy)
            outlet[i, y - 1] = (outlet[i, y - 1] + outlet_velocity * g[i, y, nx]) / (1.0 + outlet_velocity)
        # the outlet holds the far-field pressure (rho = 1): with a velocity inlet nothing else fixes the
        # density level, and it would drift (5% over a Schaefer-Turek run)
        drho, ux, uy = node_moments(outlet[:, y - 1])
        for i in range(9):
            outlet[i, y - 1] += equilibrium_i(i, 0.0, ux, uy) - equilibrium_i(i, drho, ux, uy)
            g[i, y, nx + 1] = outlet[i, y - 1]


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def y_edge_column(g, x, y_edges, wall_bottom, wall_top):
    """Column x's bottom and top ghost values; run after every row's x edges, so the corners see them."""
    ny, nx = g.shape[1] - 2, g.shape[2] - 2
    if y_edges == _Y_PERIODIC:
        for i in range(9):
            g[i, 0, x] = g[i, ny, x]
            g[i, ny + 1, x] = g[i, 1, x]
    elif y_edges == _Y_FREE_SLIP:
        for i in range(9):
            g[i, 0, x] = g[_MIRROR_Y[i], 1, x]
            g[i, ny + 1, x] = g[_MIRROR_Y[i], ny, x]
    else:  # halfway bounce-back from walls sliding along x
        for i in range(9):
            xs = min(max(x + _CX[i], 0), nx + 1)
            if _CY[i] == 1:
                g[i, 0, x] = g[_OPP[i], 1, xs] + 6.0 * _W[i] * _CX[i] * wall_bottom
            elif _CY[i] == -1:
                g[i, ny + 1, x] = g[_OPP[i], ny, xs] + 6.0 * _W[i] * _CX[i] * wall_top


@numba.njit(fastmath=True, error_model="numpy", cache=True)
def _fill_ghosts(g, outlet, x_edges, y_edges, inlet, outlet_velocity, wall_bottom, wall_top):
    """Ghost values the next pull reads: edges along y (left/right) first, then the bottom/top rows, which cover
    the corners."""
    ny, nx = g.shape[1] - 2, g.shape[2] - 2
    for y in range(1, ny + 1):
        x_edge_row(g, outlet, y, x_edges, inlet, outlet_velocity)
    for x in range(0, nx + 2):
        y_edge_column(g, x, y_edges, wall_bottom, wall_top)


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def add_force(forces, b, fx, fy, torque):
    forces[b, 0] += fx
    forces[b, 1] += fy
    forces[b, 2] += torque


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def store_absorbed(out, y, x, r, sigma, k):
    """Store one node's post-collision populations r, each relaxed towards the far field by sigma (zero outside the
    absorbing layers). The CPU bulk pass writes its stores out instead: a loop over r stops it vectorising."""
    for i in range(9):
        out[i, y, x] = r[i] - sigma * (r[i] - k[K_FAR + i])


@numba.njit(inline="always", fastmath=True, error_model="numpy")
def body_node(n, src, dst, k, s, omega_p, omega_m, sigma_x, sigma_y, links, spin, forces, pulled, regularized):
    """Redo fluid node n next to a body: Bouzidi bounce-back for its links, then the collision; add the links'
    momentum exchange to forces[body] = (F_x, F_y, torque). `pulled` is scratch space for 9 populations."""
    node_y, node_x, start, direction, q = links.node_y, links.node_x, links.start, links.direction, links.q
    body, arm_x, arm_y, far_fluid = links.body, links.arm_x, links.arm_y, links.far_fluid
    y, x = node_y[n] + 1, node_x[n] + 1
    for i in range(9):
        pulled[i] = src[i, y - _CY[i], x - _CX[i]]
    for link in range(start[n], start[n + 1]):
        i = direction[link]
        o = _OPP[i]
        b = body[link]
        qi = q[link]
        # wall velocity Omega x r, and the moving-wall term 2 w_i rho_w (c_i . u_w) / c_s^2 with rho_w = 1
        uwx = -spin[b] * arm_y[link]
        uwy = spin[b] * arm_x[link]
        moving = 6.0 * k[K_W + i] * (k[K_CX + i] * uwx + k[K_CY + i] * uwy)
        outgoing = src[o, y, x]
        if qi < 0.5 and far_fluid[link]:
            incoming = 2.0 * qi * outgoing + (1.0 - 2.0 * qi) * src[o, y + _CY[i], x + _CX[i]] + moving
        elif qi < 0.5:  # no second fluid node to interpolate from: plain bounce-back
            incoming = outgoing + moving
        else:
            incoming = (outgoing + (2.0 * qi - 1.0) * src[i, y, x] + moving) / (2.0 * qi)
        pulled[i] = incoming
        # momentum exchange: (c_o - u_w) f_o(out) - (c_i - u_w) f_i(in), with f = g + w
        f_out = outgoing + k[K_W + o]
        f_in = incoming + k[K_W + i]
        fx = (k[K_CX + o] - uwx) * f_out - (k[K_CX + i] - uwx) * f_in
        fy = (k[K_CY + o] - uwy) * f_out - (k[K_CY + i] - uwy) * f_in
        add_force(forces, b, fx, fy, arm_x[link] * fy - arm_y[link] * fx)
    r = collide(
        pulled[0],
        pulled[1],
        pulled[2],
        pulled[3],
        pulled[4],
        pulled[5],
        pulled[6],
        pulled[7],
        pulled[8],
        s,
        omega_p[x],
        omega_m[x],
        regularized,
    )
    store_absorbed(dst, y, x, r, max(sigma_x[x], sigma_y[y]), k)


@numba.njit(fastmath=True, error_model="numpy", cache=True)
def _body_nodes(src, dst, k, omega_p, omega_m, sigma_x, sigma_y, links, spin, forces):
    """Redo the nodes next to bodies (see body_node). spin[body] is each body's angular velocity
    (counter-clockwise > 0)."""
    pulled = np.empty(9, dtype=src.dtype)
    s = scalars(k)
    regularized = s.regularized != 0
    for n in range(len(links.node_y)):
        body_node(n, src, dst, k, s, omega_p, omega_m, sigma_x, sigma_y, links, spin, forces, pulled, regularized)


@numba.njit(fastmath=True, error_model="numpy", cache=True)
def _clear_solids(g, solid_y, solid_x):
    for n in range(len(solid_y)):
        for i in range(9):
            g[i, solid_y[n] + 1, solid_x[n] + 1] = 0.0


@numba.njit(fastmath=True, error_model="numpy", cache=True)
def _advance_one(g, tmp, outlet, n_steps, k, rates, edges, links, spin_from, spin_to, ramp_steps, forces):
    x_edges, y_edges, inlet, outlet_velocity, wall_bottom, wall_top = edges  # an Edges, in field order
    omega_p, omega_m, sigma_x, sigma_y, seg_start, seg_end, seg_omega_p, seg_omega_m, seg_sigma = rates  # Rates
    solid_y, solid_x = links.solid_y, links.solid_x
    forces[:] = 0.0
    spin = spin_from.copy()
    src, dst = g, tmp
    for step in range(n_steps):
        spin_at(spin_from, spin_to, ramp_blend(step, ramp_steps), spin)
        _fill_ghosts(src, outlet, x_edges, y_edges, inlet, outlet_velocity, wall_bottom, wall_top)
        stream_collide(src, dst, k, sigma_y, seg_start, seg_end, seg_omega_p, seg_omega_m, seg_sigma)
        _body_nodes(src, dst, k, omega_p, omega_m, sigma_x, sigma_y, links, spin, forces)
        _clear_solids(dst, solid_y, solid_x)
        src, dst = dst, src
    if n_steps % 2 == 1:
        g[:] = tmp
    forces /= max(n_steps, 1)


@numba.njit(parallel=True, error_model="numpy", cache=True)
def advance(g, tmp, outlet, n_steps, k, rates, edges, links, spin_from, spin_to, ramp_steps, forces):
    """Advance every env of the batch (axis 0) by n_steps, one env per thread; forces[e] gets the mean over the
    steps of (F_x, F_y, torque) per body. `rates`, `edges` and `links` are the Rates, Edges and LinkArrays
    Simulation packs; the bodies' angular velocities go from spin_from[e] to spin_to[e] over ramp_steps."""
    for e in numba.prange(g.shape[0]):
        _advance_one(
            g[e], tmp[e], outlet[e], n_steps, k, rates, edges, links, spin_from[e], spin_to[e], ramp_steps, forces[e]
        )


# The per-node helpers cuda.py compiles again as CUDA device functions, each after the helpers it calls. add_force
# is left out: the GPU port swaps in an atomic version.
DEVICE_HELPERS = (
    scalars,
    equilibrium_parts,
    relax_pair,
    equilibrium_pair,
    regularized_collision,
    collide,
    node_moments,
    equilibrium_i,
    x_edge_row,
    y_edge_column,
    store_absorbed,
    body_node,
    spin_at,
)
