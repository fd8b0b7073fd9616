"""The plain numpy reference of the fused kernels: the same scheme, one array operation at a time (slow, clear).
Tests hold the numba kernels to it."""

from __future__ import annotations

import numpy as np

from .boundary import Links, XEdges, YEdges
from .collision import collide
from .equilibrium import equilibrium, moments
from .flows import Flow
from .lattice import CX, CY, MIRROR_Y, OPPOSITE, W
from .sponge import far_field


def fill_ghosts(g: np.ndarray, outlet: np.ndarray, flow: Flow) -> None:
    ny, nx = flow.ny, flow.nx
    rows = slice(1, ny + 1)
    if flow.x_edges == XEdges.PERIODIC:
        g[:, rows, 0] = g[:, rows, nx]
        g[:, rows, nx + 1] = g[:, rows, 1]
    elif flow.x_edges == XEdges.WALL:
        for i in range(9):
            # ghost (0, y) feeds node (1, y + c_y) with what that node sent the other way
            if CX[i] != 0:
                ghost_x, node_x = (0, 1) if CX[i] == 1 else (nx + 1, nx)
                target = np.arange(1, ny + 1) + CY[i]
                ok = (target >= 1) & (target <= ny)
                g[i, np.arange(1, ny + 1)[ok], ghost_x] = g[OPPOSITE[i], target[ok], node_x]
    else:
        delta_rho, ux, uy = moments(g[:, rows, 1])
        inlet = flow.inlet_profile()
        g[:, rows, 0] = g[:, rows, 1] + equilibrium(delta_rho, inlet, 0.0) - equilibrium(delta_rho, ux, uy)
        u = flow.outlet_velocity
        outlet[:] = (outlet + u * g[:, rows, nx]) / (1 + u)
        delta_rho, ux, uy = moments(outlet)
        outlet += equilibrium(np.zeros_like(delta_rho), ux, uy) - equilibrium(delta_rho, ux, uy)
        g[:, rows, nx + 1] = outlet
    if flow.y_edges == YEdges.PERIODIC:
        g[:, 0, :] = g[:, ny, :]
        g[:, ny + 1, :] = g[:, 1, :]
    elif flow.y_edges == YEdges.FREE_SLIP:
        g[:, 0, :] = g[MIRROR_Y, 1, :]
        g[:, ny + 1, :] = g[MIRROR_Y, ny, :]
    else:
        columns = np.arange(nx + 2)
        bottom, top = flow.wall_velocity
        for i in range(9):
            source = np.clip(columns + CX[i], 0, nx + 1)
            if CY[i] == 1:
                g[i, 0, :] = g[OPPOSITE[i], 1, source] + 6 * W[i] * CX[i] * bottom
            elif CY[i] == -1:
                g[i, ny + 1, :] = g[OPPOSITE[i], ny, source] + 6 * W[i] * CX[i] * top


def step(
    g: np.ndarray,
    outlet: np.ndarray,
    flow: Flow,
    links: Links,
    rates: tuple[np.ndarray, ...],
    spin,
    regularized: bool = False,
):
    """One step of one env: returns the new padded grid and (n_bodies, 3) momentum exchange (F_x, F_y, torque).
    rates: omega+, omega- and sigma per padded column, sigma per padded row; spin: each body's angular velocity;
    regularized: the regularized collision instead of TRT."""
    fill_ghosts(g, outlet, flow)
    ny, nx = flow.ny, flow.nx
    pulled = np.empty((9, ny, nx), dtype=g.dtype)
    for d in range(9):
        pulled[d] = g[d, 1 - CY[d] : ny + 1 - CY[d], 1 - CX[d] : nx + 1 - CX[d]]
    forces = np.zeros((len(flow.bodies), 3))
    if links.n_links:
        per_node = np.diff(links.start)
        ly, lx = np.repeat(links.node_y, per_node), np.repeat(links.node_x, per_node)
        i, o, q, b = links.direction, OPPOSITE[links.direction], links.q, links.body
        y, x = ly + 1, lx + 1
        uwx, uwy = -spin[b] * links.arm_y, spin[b] * links.arm_x
        moving = 6 * W[i] * (CX[i] * uwx + CY[i] * uwy)
        outgoing = g[o, y, x].astype(np.float64)
        far_y, far_x = np.clip(y + CY[i], 0, ny + 1), np.clip(x + CX[i], 0, nx + 1)
        far = g[o, far_y, far_x].astype(np.float64)
        own = g[i, y, x].astype(np.float64)
        near = np.where(links.far_fluid, 2 * q * outgoing + (1 - 2 * q) * far, outgoing) + moving
        beyond = (outgoing + (2 * q - 1) * own + moving) / (2 * q)
        incoming = np.where(q < 0.5, near, beyond)
        pulled[i, ly, lx] = incoming
        f_out, f_in = outgoing + W[o], incoming + W[i]
        fx = (CX[o] - uwx) * f_out - (CX[i] - uwx) * f_in
        fy = (CY[o] - uwy) * f_out - (CY[i] - uwy) * f_in
        torque = links.arm_x * fy - links.arm_y * fx
        for column, values in enumerate((fx, fy, torque)):
            np.add.at(forces[:, column], b, values)
    new = np.zeros_like(g)
    omega_p, omega_m, sigma_x, sigma_y = rates
    post = collide(pulled, omega_p[1:-1], omega_m[1:-1], regularized=regularized)
    sigma = np.maximum(sigma_x[None, 1:-1], sigma_y[1:-1, None])
    new[:, 1:-1, 1:-1] = post - sigma * (post - far_field(flow.sponge, g.dtype)[:, None, None])
    new[:, links.solid_y + 1, links.solid_x + 1] = 0
    return new, forces
