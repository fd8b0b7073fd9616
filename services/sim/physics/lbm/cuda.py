"""The fused scheme on a GPU (numba-cuda), every env of a batch in each launch, the state resident on the device.

The physics is not written twice: the per-node helpers of kernels.py (the collision, the edges of one row or
column, one body node) are compiled again here as CUDA device functions, from their own Python source, with their
global names rebound to the device versions (`_device`). What differs is only how the work is spread: one thread
per fluid node (bulk), per row or column (edges), per body node (Bouzidi links, forces by atomic adds), per solid
node; five launches per lattice step, all envs in each. Runs under numba's CUDA simulator (NUMBA_ENABLE_CUDASIM=1)
without a GPU: that is how the default tests check it against the numpy reference.
"""

from __future__ import annotations

import types
from typing import Any

import numpy as np
from numba import cuda

from . import kernels

THREADS_X = 128  # threads per block along x (coalesced loads of one row)
THREADS_LINEAR = 128


@cuda.jit(device=True, inline=True)
def _add_force_atomic(forces, b, fx, fy, torque):
    cuda.atomic.add(forces, (b, 0), fx)
    cuda.atomic.add(forces, (b, 1), fy)
    cuda.atomic.add(forces, (b, 2), torque)


def _device(function: Any, namespace: dict[str, Any]) -> Any:
    """A CUDA device function from an njit function's Python source, its globals overlaid by `namespace`."""
    source = function.py_func
    scope = {**source.__globals__, **namespace}
    clone = types.FunctionType(source.__code__, scope, source.__name__, source.__defaults__, source.__closure__)
    return cuda.jit(device=True, inline=True)(clone)


def _device_helpers() -> dict[str, Any]:
    """kernels.DEVICE_HELPERS as device functions, by name; each clone sees the device versions of those before it,
    and the atomic add_force."""
    # (numba's Dispatcher forwards __name__ to its function; its annotations do not say so)
    namespace: dict[str, Any] = {kernels.add_force.__name__: _add_force_atomic}  # type: ignore[attr-defined]
    for helper in kernels.DEVICE_HELPERS:
        namespace[helper.__name__] = _device(helper, namespace)  # type: ignore[union-attr]
    return namespace


_D = _device_helpers()
scalars, collide, spin_at = _D["scalars"], _D["collide"], _D["spin_at"]
x_edge_row, y_edge_column, body_node, store_absorbed = (
    _D["x_edge_row"],
    _D["y_edge_column"],
    _D["body_node"],
    _D["store_absorbed"],
)


@cuda.jit(fastmath=True)
def _x_edges(g, outlet, x_edges, inlet, outlet_velocity):
    y, e = cuda.grid(2)
    if e < g.shape[0] and y < g.shape[2] - 2:
        x_edge_row(g[e], outlet[e], y + 1, x_edges, inlet, outlet_velocity)


@cuda.jit(fastmath=True)
def _y_edges(g, y_edges, wall_bottom, wall_top):
    x, e = cuda.grid(2)
    if e < g.shape[0] and x < g.shape[3]:
        y_edge_column(g[e], x, y_edges, wall_bottom, wall_top)


@cuda.jit(fastmath=True)
def _bulk(src, dst, k, omega_p, omega_m, sigma_x, sigma_y, regularized):
    """Stream (pull) and collide every node of the fluid grid; one thread per node."""
    x, y, e = cuda.grid(3)
    if e >= src.shape[0] or y >= src.shape[2] - 2 or x >= src.shape[3] - 2:
        return
    x, y = x + 1, y + 1
    g, out = src[e], dst[e]
    s = scalars(k)
    r = collide(
        g[0, y, x],
        g[1, y, x - 1],
        g[2, y - 1, x],
        g[3, y, x + 1],
        g[4, y + 1, x],
        g[5, y - 1, x - 1],
        g[6, y - 1, x + 1],
        g[7, y + 1, x + 1],
        g[8, y + 1, x - 1],
        s,
        omega_p[x],
        omega_m[x],
        regularized,
    )
    store_absorbed(out, y, x, r, max(sigma_x[x], sigma_y[y]), k)


@cuda.jit(fastmath=True)
def _bodies(src, dst, k, omega_p, omega_m, sigma_x, sigma_y, links, spin_from, spin_to, blend, forces, regularized):
    """Redo the nodes next to bodies, one thread per node; the bodies spin at from + (to - from) * blend."""
    n, e = cuda.grid(2)
    if e >= src.shape[0] or n >= links.node_y.shape[0]:
        return
    spin = cuda.local.array(8, dtype=np.float64)  # at most 8 bodies per flow (checked by the host)
    spin_at(spin_from[e], spin_to[e], blend, spin[: spin_from.shape[1]])
    pulled = cuda.local.array(9, dtype=src.dtype)
    s = scalars(k)
    body_node(n, src[e], dst[e], k, s, omega_p, omega_m, sigma_x, sigma_y, links, spin, forces[e], pulled, regularized)


@cuda.jit
def _probe_density(g, env, rows, columns, out):
    p = cuda.grid(1)
    if p < rows.shape[0]:
        total = 0.0
        for i in range(9):
            total += g[env, i, rows[p] + 1, columns[p] + 1]
        out[p] = total


@cuda.jit
def _clear_solids(g, solid_y, solid_x):
    n, e = cuda.grid(2)
    if e < g.shape[0] and n < solid_y.shape[0]:
        for i in range(9):
            g[e, i, solid_y[n] + 1, solid_x[n] + 1] = 0.0


MAX_BODIES = 8


def _blocks(count: int, per_block: int) -> int:
    return max(1, -(-count // per_block))


class DeviceState:
    """A batch's arrays on the GPU and the launches that advance them (used by Simulation(backend="cuda"))."""

    def __init__(self, g: np.ndarray, outlet: np.ndarray, k: np.ndarray, rates: Any, edges: Any, links: Any) -> None:
        self.g, self.tmp = cuda.to_device(g), cuda.device_array_like(g)
        self.outlet = cuda.to_device(outlet)
        self.k = cuda.to_device(k)
        omega_p, omega_m, sigma_x, sigma_y = rates
        self.omega_p, self.omega_m = cuda.to_device(omega_p), cuda.to_device(omega_m)
        self.sigma_x, self.sigma_y = cuda.to_device(sigma_x), cuda.to_device(sigma_y)
        self.edges = edges
        self.inlet = cuda.to_device(np.ascontiguousarray(edges.inlet))
        self.links = kernels.LinkArrays(*(cuda.to_device(np.ascontiguousarray(a)) for a in links))
        self.regularized = bool(k[kernels.K_REGULARIZED] != 0)
        self.n_links = len(links.node_y)
        self.n_solids = len(links.solid_y)

    def upload(self, g: np.ndarray, outlet: np.ndarray) -> None:
        self.g.copy_to_device(g)
        self.outlet.copy_to_device(outlet)

    def download(self, g: np.ndarray, outlet: np.ndarray) -> None:
        self.g.copy_to_host(g)
        self.outlet.copy_to_host(outlet)

    def probe_density(self, env: int, rows: np.ndarray, columns: np.ndarray) -> np.ndarray:
        out = cuda.device_array(len(rows), dtype=np.float64)
        rows_d, columns_d = cuda.to_device(np.ascontiguousarray(rows)), cuda.to_device(np.ascontiguousarray(columns))
        _probe_density[_blocks(len(rows), THREADS_LINEAR), THREADS_LINEAR](self.g, env, rows_d, columns_d, out)
        return out.copy_to_host()

    def advance(self, n_steps: int, spin_from: np.ndarray, spin_to: np.ndarray, ramp_steps: int) -> np.ndarray:
        n_envs, _, rows, columns = self.g.shape
        ny, nx = rows - 2, columns - 2
        if spin_from.shape[1] > MAX_BODIES:
            raise ValueError(f"the CUDA kernels take at most {MAX_BODIES} bodies, not {spin_from.shape[1]}")
        forces = cuda.to_device(np.zeros((n_envs, spin_from.shape[1], 3)))
        spin_from_d, spin_to_d = cuda.to_device(spin_from), cuda.to_device(spin_to)
        edges = self.edges
        launch_rows = (_blocks(ny, THREADS_LINEAR), n_envs), (THREADS_LINEAR, 1)
        launch_columns = (_blocks(nx + 2, THREADS_LINEAR), n_envs), (THREADS_LINEAR, 1)
        launch_bulk = (_blocks(nx, THREADS_X), ny, n_envs), (THREADS_X, 1, 1)
        launch_links = (_blocks(self.n_links, THREADS_LINEAR), n_envs), (THREADS_LINEAR, 1)
        launch_solids = (_blocks(self.n_solids, THREADS_LINEAR), n_envs), (THREADS_LINEAR, 1)
        src, dst = self.g, self.tmp
        for step in range(n_steps):
            blend = kernels.ramp_blend(step, ramp_steps)
            _x_edges[launch_rows](src, self.outlet, edges.x_edges, self.inlet, edges.outlet_velocity)
            _y_edges[launch_columns](src, edges.y_edges, edges.wall_bottom, edges.wall_top)
            _bulk[launch_bulk](
                src, dst, self.k, self.omega_p, self.omega_m, self.sigma_x, self.sigma_y, self.regularized
            )
            if self.n_links:
                _bodies[launch_links](
                    src,
                    dst,
                    self.k,
                    self.omega_p,
                    self.omega_m,
                    self.sigma_x,
                    self.sigma_y,
                    self.links,
                    spin_from_d,
                    spin_to_d,
                    blend,
                    forces,
                    self.regularized,
                )
            if self.n_solids:
                _clear_solids[launch_solids](dst, self.links.solid_y, self.links.solid_x)
            src, dst = dst, src
        self.g, self.tmp = src, dst  # the newest populations, without a copy
        return forces.copy_to_host() / max(n_steps, 1)


def available() -> bool:
    """Whether a CUDA device (or the simulator) can run the kernels."""
    try:
        return bool(cuda.is_available())
    except Exception:  # no driver at all
        return False
