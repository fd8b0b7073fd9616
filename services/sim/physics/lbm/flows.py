"""Flow set-ups: a domain, its edges, its bodies and its initial state, in lattice units (dx = dt = 1).

Node (j, i) of the grid sits at x = i, y = j. Halfway walls on y edges lie half a cell outside the outer nodes, so
a wall-bounded channel of ny nodes has height H = ny.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .boundary import Body, Disk, HalfDisk, XEdges, YEdges
from .collision import Collision
from .lattice import tau_from_viscosity
from .sponge import Sponge


@dataclass(frozen=True)
class Flow:
    nx: int
    ny: int
    x_edges: XEdges = XEdges.PERIODIC
    y_edges: YEdges = YEdges.PERIODIC
    bodies: tuple[Body, ...] = ()
    # CHANNEL edges: inflow u_x per row (uniform if a scalar) and the convective outlet's speed
    inlet_velocity: float | tuple[float, ...] = 0.0
    outlet_velocity: float = 0.0
    # WALL y edges: the bottom and top walls' speeds along x
    wall_velocity: tuple[float, float] = (0.0, 0.0)
    sponge: Sponge | None = None
    # initial velocity field (ny, nx) each, or None for rest
    initial_velocity: tuple[np.ndarray, np.ndarray] | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if self.nx < 2 or self.ny < 2:
            raise ValueError(f"the grid needs at least 2 x 2 nodes, got {self.nx} x {self.ny}")

    def inlet_profile(self) -> np.ndarray:
        profile = np.broadcast_to(np.asarray(self.inlet_velocity, dtype=np.float64), (self.ny,))
        return np.ascontiguousarray(profile)


@dataclass(frozen=True)
class WakeGeometry:
    """A semi-cylinder with a small rotating control cylinder, in uniform inflow between free-slip walls. Lengths in
    body diameters D unless named cells. By default (CylinderWake-v0) the curved side is upstream and the control
    cylinder sits just behind the flat base, its top flush with the upper shoulder; `control_at` places its centre
    anywhere else, relative to the body's centre (the middle of the flat face), and `curved_side` turns the body."""

    diameter: int = 48  # D, in cells
    reynolds: float = 500.0  # U D / nu
    inflow: float = 0.04  # U in lattice units (Mach 0.07; a control surface at xi = 6 moves at 3 U = 0.12)
    length: float = 16.0  # domain, in D
    height: float = 6.0
    base_x: float = 4.0  # distance from the inlet to the flat base
    control_diameter: float = 0.25  # d / D
    control_gap: float = 1 / 16  # gap between the base and the control cylinder, over D
    control_at: tuple[float, float] | None = None  # the control cylinder's centre from the body's centre, in D
    curved_side: str = "upstream"  # the semi-cylinder's curved side: "upstream" or "downstream"
    collision: Collision = "trt"  # "trt" or "regularized" (collision.py): the scheme is part of the set-up
    # absorbing layers, in D: inlet, outlet, top and bottom; their tau and far-field relaxation rate
    sponge_widths: tuple[float, float, float] = (1.0, 2.0, 0.5)
    sponge_tau: float = 0.6
    sponge_strength: float = 0.05

    @property
    def sponge(self) -> Sponge:
        inlet, outlet, lateral = (round(w * self.diameter) for w in self.sponge_widths)
        return Sponge(inlet, outlet, lateral, self.sponge_tau, self.sponge_strength, self.inflow)

    @property
    def tau(self) -> float:
        return tau_from_viscosity(self.inflow * self.diameter / self.reynolds)

    @property
    def shape(self) -> tuple[int, int]:
        return round(self.length * self.diameter), round(self.height * self.diameter)

    @property
    def body(self) -> HalfDisk:
        ny = self.shape[1]
        return HalfDisk((self.base_x * self.diameter, (ny - 1) / 2), self.diameter / 2, self.curved_side)

    @property
    def rear_x(self) -> float:
        """The body's most downstream x (cells): where the wake, and the probe grid, begin."""
        centre_x = self.body.center[0]
        return centre_x if self.curved_side == "upstream" else centre_x + self.diameter / 2

    @property
    def control(self) -> Disk:
        base_x, axis_y = self.body.center
        radius = self.control_diameter * self.diameter / 2
        if self.control_at is not None:
            dx, dy = self.control_at
            return Disk((base_x + dx * self.diameter, axis_y + dy * self.diameter), radius)
        centre = (base_x + self.control_gap * self.diameter + radius, axis_y + self.diameter / 2 - radius)
        return Disk(centre, radius)

    @property
    def steps_per_time_unit(self) -> float:
        """Lattice steps per convective time D / U."""
        return self.diameter / self.inflow

    def flow(self) -> Flow:
        nx, ny = self.shape
        return Flow(
            nx=nx,
            ny=ny,
            x_edges=XEdges.CHANNEL,
            y_edges=YEdges.FREE_SLIP,
            bodies=(self.body, self.control),
            inlet_velocity=self.inflow,
            outlet_velocity=self.inflow,
            sponge=self.sponge,
            initial_velocity=(np.full((ny, nx), self.inflow), np.zeros((ny, nx))),
        )


def parabolic_profile(ny: int, u_max: float) -> np.ndarray:
    """Poiseuille profile across a channel of height ny with halfway walls (node j at distance j + 1/2)."""
    y = np.arange(ny) + 0.5
    return 4 * u_max * y * (ny - y) / ny**2


def schafer_turek(diameter: int, reynolds: float, u_mean: float) -> tuple[Flow, float]:
    """Schaefer & Turek (1996) 2D-1/2D-2: a cylinder of diameter D = 0.1 m in a 2.2 m x 0.41 m channel, its centre
    0.2 m from the inlet and 0.2 m above the bottom wall; parabolic inflow of mean speed u_mean. Returns the flow
    and tau for the requested Reynolds number (u_mean D / nu)."""
    cells_per_metre = diameter / 0.1
    nx, ny = round(2.2 * cells_per_metre), round(0.41 * cells_per_metre)
    u_max = 1.5 * u_mean
    nu = u_mean * diameter / reynolds
    centre = (0.2 * cells_per_metre - 1.0, 0.2 * cells_per_metre - 0.5)  # inlet at x = -1, bottom wall at -1/2
    profile = parabolic_profile(ny, u_max)
    flow = Flow(
        nx=nx,
        ny=ny,
        x_edges=XEdges.CHANNEL,
        y_edges=YEdges.WALL,
        bodies=(Disk(centre, diameter / 2),),
        inlet_velocity=tuple(profile),
        outlet_velocity=u_mean,
        initial_velocity=(np.broadcast_to(profile[:, None], (ny, nx)).copy(), np.zeros((ny, nx))),
    )
    return flow, tau_from_viscosity(nu)


def channel(nx: int, ny: int, u_max: float) -> Flow:
    """Plane Poiseuille flow: parabolic inflow, no-slip walls, convective outlet, started from rest."""
    profile = parabolic_profile(ny, u_max)
    return Flow(
        nx=nx,
        ny=ny,
        x_edges=XEdges.CHANNEL,
        y_edges=YEdges.WALL,
        inlet_velocity=tuple(profile),
        outlet_velocity=2 * u_max / 3,
    )


def shear_wave(n: int, amplitude: float) -> Flow:
    """u_x = A sin(2 pi y / n) on a periodic n x n box; it decays as exp(-nu k^2 t) with k = 2 pi / n."""
    y = np.arange(n)[:, None] * np.ones((1, n))
    ux = amplitude * np.sin(2 * np.pi * y / n)
    return Flow(nx=n, ny=n, initial_velocity=(ux, np.zeros_like(ux)))


def lid_driven_box(n: int, lid_velocity: float) -> Flow:
    """A closed square box whose top wall slides along x: no fluid leaves, so mass must be conserved."""
    return Flow(nx=n, ny=n, x_edges=XEdges.WALL, y_edges=YEdges.WALL, wall_velocity=(0.0, lid_velocity))


def taylor_couette(outer_radius: float, inner_radius: float) -> Flow:
    """Fluid between a rotating inner cylinder and a fixed outer one, centred in a periodic box (the box never
    sees fluid: everything beyond the outer radius is solid)."""
    n = int(np.ceil(2 * outer_radius)) + 4
    centre = ((n - 1) / 2, (n - 1) / 2)
    return Flow(nx=n, ny=n, bodies=(Disk(centre, inner_radius), Disk(centre, outer_radius, solid_outside=True)))


def taylor_couette_velocity(r: np.ndarray, inner_radius: float, outer_radius: float, omega: float) -> np.ndarray:
    """Analytic azimuthal speed u_theta(r) = A r + B / r with the inner wall at Omega R1 and the outer at rest."""
    a = -omega * inner_radius**2 / (outer_radius**2 - inner_radius**2)
    b = omega * inner_radius**2 * outer_radius**2 / (outer_radius**2 - inner_radius**2)
    return a * r + b / r
