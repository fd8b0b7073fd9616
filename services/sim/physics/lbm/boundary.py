"""Boundaries: solid bodies with Bouzidi interpolated bounce-back, and the rules for the domain's four edges.

Edges are ghost layers filled before each step (cheap: O(perimeter)), so the bulk kernel streams without branches.
Bodies are lists of *links*: a fluid node x whose neighbour x - c_i lies inside a body receives its population i
by interpolated bounce-back (Bouzidi, Firdaouss & Lallemand 2001) from the wall at fraction q along the link,
with the wall's velocity u_w = Omega x r added for rotating bodies. The same links give the momentum-exchange force
(with the Galilean correction of Wen et al. 2014 for moving walls) and the torque about each body's centre.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from typing import Protocol

import numpy as np

from .lattice import CX, CY


class XEdges(IntEnum):
    PERIODIC = 0
    WALL = 1  # stationary no-slip walls, halfway bounce-back
    CHANNEL = 2  # velocity inlet on the left (non-equilibrium extrapolation), convective outlet on the right


class YEdges(IntEnum):
    PERIODIC = 0
    FREE_SLIP = 1  # specular reflection
    WALL = 2  # no-slip walls (halfway bounce-back), each moving along x at its own speed


class Body(Protocol):
    @property
    def center(self) -> tuple[float, float]: ...  # read-only: the bodies are frozen dataclasses

    def contains(self, x: np.ndarray, y: np.ndarray) -> np.ndarray: ...


@dataclass(frozen=True)
class Disk:
    """A cylinder; `solid_outside=True` makes it the outer wall of an annulus (Taylor-Couette)."""

    center: tuple[float, float]
    radius: float
    solid_outside: bool = False

    def contains(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        inside = (x - self.center[0]) ** 2 + (y - self.center[1]) ** 2 <= self.radius**2
        return ~inside if self.solid_outside else inside


@dataclass(frozen=True)
class HalfDisk:
    """A semi-cylinder with its flat face at x = center x: curved side upstream (-x, a D-section shedding from its
    base corners) or downstream (+x, the flat face meeting the flow)."""

    center: tuple[float, float]
    radius: float
    curved_side: str = "upstream"

    def __post_init__(self) -> None:
        if self.curved_side not in ("upstream", "downstream"):
            raise ValueError(f"curved_side must be 'upstream' or 'downstream', not {self.curved_side!r}")

    def contains(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        dx, dy = x - self.center[0], y - self.center[1]
        half = dx <= 0 if self.curved_side == "upstream" else dx >= 0
        return (dx * dx + dy * dy <= self.radius**2) & half


@dataclass(frozen=True)
class Links:
    """Bouzidi links grouped by fluid node (CSR: node k owns links start[k]:start[k+1]). Coordinates are node
    indices of the unpadded grid (x along axis 1, y along axis 0)."""

    node_y: np.ndarray
    node_x: np.ndarray
    start: np.ndarray
    direction: np.ndarray  # the incoming direction i (its upstream neighbour x - c_i is solid)
    q: np.ndarray  # wall position along the link from x towards x - c_i, in (0, 1]
    body: np.ndarray
    arm_x: np.ndarray  # wall point minus the body's centre (for u_w = Omega x r and the torque)
    arm_y: np.ndarray
    far_fluid: np.ndarray  # is x + c_i fluid (needed by the q < 1/2 interpolation)?
    solid_y: np.ndarray
    solid_x: np.ndarray

    @property
    def n_links(self) -> int:
        return len(self.direction)


def _wall_fraction(body: Body, x0: np.ndarray, y0: np.ndarray, dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """First t in (0, 1] where x0 + t d enters the body (bisection; x0 fluid, x0 + d solid)."""
    low, high = np.zeros_like(x0), np.ones_like(x0)
    for _ in range(48):
        mid = 0.5 * (low + high)
        solid = body.contains(x0 + mid * dx, y0 + mid * dy)
        high = np.where(solid, mid, high)
        low = np.where(solid, low, mid)
    return high


def build_links(bodies: tuple[Body, ...], nx: int, ny: int) -> Links:
    ys, xs = np.mgrid[0:ny, 0:nx].astype(np.float64)
    owner = np.full((ny, nx), -1, dtype=np.int64)
    for index, body in reversed(list(enumerate(bodies))):  # the first body listed owns overlapping nodes
        owner[body.contains(xs, ys)] = index
    solid = owner >= 0
    rows: list[np.ndarray] = []
    for i in range(1, 9):
        sy, sx = ys - CY[i], xs - CX[i]  # upstream neighbour of each node for direction i
        inside = (sy >= 0) & (sy < ny) & (sx >= 0) & (sx < nx)
        hit = np.zeros_like(solid)
        hit[inside] = solid[sy[inside].astype(np.int64), sx[inside].astype(np.int64)]
        hit &= ~solid
        fy, fx = np.nonzero(hit)
        if len(fy) == 0:
            continue
        body_index = owner[fy - CY[i], fx - CX[i]]
        q = np.empty(len(fy))
        arm = np.empty((len(fy), 2))
        for b, body in enumerate(bodies):
            mine = body_index == b
            x0, y0 = fx[mine].astype(np.float64), fy[mine].astype(np.float64)
            dx, dy = np.full_like(x0, -CX[i]), np.full_like(y0, -CY[i])
            q[mine] = _wall_fraction(body, x0, y0, dx, dy)
            arm[mine, 0] = x0 + q[mine] * dx - body.center[0]
            arm[mine, 1] = y0 + q[mine] * dy - body.center[1]
        ffy, ffx = fy + CY[i], fx + CX[i]
        inside_far = (ffy >= 0) & (ffy < ny) & (ffx >= 0) & (ffx < nx)
        far_fluid = np.zeros(len(fy), dtype=bool)
        far_fluid[inside_far] = ~solid[ffy[inside_far], ffx[inside_far]]
        rows.append(np.column_stack([fy, fx, np.full(len(fy), i), q, body_index, arm, far_fluid]))
    table = np.concatenate(rows) if rows else np.zeros((0, 8))
    table = table[np.lexsort((table[:, 2], table[:, 1], table[:, 0]))]
    node_keys = table[:, 0].astype(np.int64) * nx + table[:, 1].astype(np.int64)
    first = np.flatnonzero(np.r_[True, node_keys[1:] != node_keys[:-1]]) if len(table) else np.zeros(0, np.int64)
    solid_y, solid_x = np.nonzero(solid)
    return Links(
        node_y=table[first, 0].astype(np.int64),
        node_x=table[first, 1].astype(np.int64),
        start=np.r_[first, len(table)].astype(np.int64),
        direction=table[:, 2].astype(np.int64),
        q=table[:, 3].copy(),
        body=table[:, 4].astype(np.int64),
        arm_x=table[:, 5].copy(),
        arm_y=table[:, 6].copy(),
        far_fluid=table[:, 7].astype(bool),
        solid_y=solid_y.astype(np.int64),
        solid_x=solid_x.astype(np.int64),
    )
