"""Validation cases of the solver against analytic solutions and published benchmarks. Each takes its resolution
as an argument: the default test suite runs them small (seconds), `bench/lbm_validation.py` at full size."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import flows
from .lattice import viscosity_from_tau
from .simulation import Collision, Simulation


@dataclass(frozen=True)
class Measured:
    value: float
    detail: dict


def poiseuille_viscosity(height: int = 20, tau: float = 0.8, u_max: float = 0.02) -> Measured:
    """Plane Poiseuille flow: the viscosity recovered from the steady pressure gradient, dp/dx = -8 rho nu u_max/H^2,
    over the nominal (tau - 1/2)/3; also the worst deviation of the mid-channel profile from the parabola."""
    length = 6 * height
    sim = Simulation(flows.channel(length, height, u_max), tau, dtype=np.float64)
    nu = viscosity_from_tau(tau)
    sim.advance(int(4 * height**2 / nu))
    delta_rho, ux, _ = sim.macroscopic()
    pressure = delta_rho[0].mean(axis=0) / 3
    middle = slice(length // 3, 2 * length // 3)
    gradient = np.polyfit(np.arange(length)[middle], pressure[middle], 1)[0]
    # a velocity inlet and a convective outlet leave the density level free to drift, so divide by the local
    # density: dp/dx = rho nu u''
    rho = 1 + delta_rho[0][:, middle].mean()
    nu_measured = -gradient * height**2 / (8 * u_max * rho)
    profile = ux[0, :, length // 2]
    exact = flows.parabolic_profile(height, u_max)
    return Measured(
        nu_measured / nu,
        {
            "nu": nu,
            "nu_measured": nu_measured,
            "mean_density": float(rho),
            "profile_error": float(np.abs(profile - exact).max() / u_max),
        },
    )


def shear_wave_viscosity(
    n: int = 32, tau: float = 0.6, amplitude: float = 0.01, collision: Collision = "trt"
) -> Measured:
    """A decaying shear wave u_x = A sin(k y) exp(-nu k^2 t): fitted nu over the nominal."""
    sim = Simulation(flows.shear_wave(n, amplitude), tau, dtype=np.float64, collision=collision)
    nu = viscosity_from_tau(tau)
    k = 2 * np.pi / n
    mode = np.sin(k * np.arange(n))
    times, amplitudes = [], []
    decay_steps = int(1.0 / (nu * k * k))  # one e-folding
    for _ in range(10):
        sim.advance(decay_steps // 10)
        _, ux, _ = sim.macroscopic()
        times.append(sim.time[0])
        amplitudes.append(float(ux[0].mean(axis=1) @ mode / (mode @ mode)))
    rate = -np.polyfit(times, np.log(amplitudes), 1)[0]
    return Measured(rate / (k * k) / nu, {"nu": nu, "nu_measured": rate / (k * k)})


def closed_box_mass_drift(n: int = 64, tau: float = 0.6, lid: float = 0.05, steps: int = 5000) -> Measured:
    """Relative change of total mass in a lid-driven closed box (float32 storage, float64 sums)."""
    sim = Simulation(flows.lid_driven_box(n, lid), tau)
    mass = []
    for _ in range(10):
        sim.advance(steps // 10)
        mass.append(n * n + float(sim.g[0, :, 1:-1, 1:-1].sum(dtype=np.float64)))
    drift = max(abs(m - n * n) for m in mass) / (n * n)
    _, ux, uy = sim.macroscopic()
    return Measured(drift, {"max_speed_over_lid": float(np.hypot(ux, uy).max() / lid)})


def taylor_couette_error(outer_radius: float, tau: float = 0.8, reynolds: float = 2.0) -> Measured:
    """Relative L2 error of u_theta between a rotating inner cylinder (R1 = R2/2) and a fixed outer one at steady
    state, against A r + B / r: the moving curved walls (Bouzidi + Omega x r). Diffusive scaling (fixed tau and
    Re = Omega R1 (R2 - R1) / nu, so the Mach number falls with the grid spacing) isolates the wall's order of
    accuracy from compressibility. detail["torque_ratio"]: momentum-exchange torque on the inner cylinder over the
    analytic 4 pi mu Omega R1^2 R2^2 / (R2^2 - R1^2)."""
    inner_radius = outer_radius / 2
    flow = flows.taylor_couette(outer_radius, inner_radius)
    sim = Simulation(flow, tau, dtype=np.float64)
    nu = viscosity_from_tau(tau)
    omega = reynolds * nu / (inner_radius * (outer_radius - inner_radius))
    sim.spin[0, 0] = omega
    sim.advance(int(3 * (outer_radius - inner_radius) ** 2 / nu))
    torque = sim.advance(100)[0, 0, 2]
    _, ux, uy = sim.macroscopic()
    ys, xs = np.mgrid[0 : flow.ny, 0 : flow.nx]
    cx, cy = flow.bodies[0].center
    dx, dy = xs - cx, ys - cy
    r = np.hypot(dx, dy)
    fluid = ~sim.solid
    u_theta = (-dy * ux[0] + dx * uy[0]) / np.where(r > 0, r, 1)
    exact = flows.taylor_couette_velocity(r, inner_radius, outer_radius, omega)
    error = np.sqrt(np.sum((u_theta - exact)[fluid] ** 2) / np.sum(exact[fluid] ** 2))
    r1, r2 = inner_radius, outer_radius
    exact_torque = -4 * np.pi * nu * omega * r1**2 * r2**2 / (r2**2 - r1**2)  # the fluid brakes the inner cylinder
    return Measured(
        float(error),
        {"outer_radius": outer_radius, "nodes": int(fluid.sum()), "torque_ratio": float(torque / exact_torque)},
    )


def _drag_lift(forces: np.ndarray, u_mean: float, diameter: int) -> tuple[float, float]:
    scale = 0.5 * u_mean**2 * diameter
    return float(forces[0, 0, 0] / scale), float(forces[0, 0, 1] / scale)


def schafer_turek_steady(diameter: int = 20, u_mean: float | None = None) -> Measured:
    """2D-1 (Re = 20): the steady drag coefficient 2 F_x / (rho U_mean^2 D); reference 5.57-5.59. The default
    u_mean = 0.5 / D keeps tau at 0.575 and makes the Mach number fall with the grid spacing (diffusive scaling):
    at a fixed u_mean = 0.05 the drag stays about 2% high on every grid, a compressibility error."""
    u_mean = 0.5 / diameter if u_mean is None else u_mean
    flow, tau = flows.schafer_turek(diameter, 20.0, u_mean)
    sim = Simulation(flow, tau)
    flow_through = int(flow.nx / u_mean)
    previous, drag = np.inf, np.nan
    for _ in range(40):
        drag, lift = _drag_lift(sim.advance(max(flow_through // 8, 1)), u_mean, diameter)
        if abs(drag - previous) < 1e-4 * abs(drag):
            break
        previous = drag
    return Measured(drag, {"lift": lift, "tau": tau, "steps": int(sim.time[0])})


def schafer_turek_unsteady(
    diameter: int = 20, u_mean: float | None = None, periods: int = 8, collision: Collision = "trt"
) -> Measured:
    """2D-2 (Re = 100): Strouhal number f D / U_mean from the lift signal once shedding is periodic, and the
    maximum drag coefficient; references St 0.295-0.305, max C_D 3.22-3.24. Returns St; detail has max C_D. The
    default u_mean = 1 / D keeps tau at 0.53 (diffusive scaling, as for 2D-1)."""
    u_mean = 1.0 / diameter if u_mean is None else u_mean
    flow, tau = flows.schafer_turek(diameter, 100.0, u_mean)
    sim = Simulation(flow, tau, collision=collision)
    period = diameter / (0.3 * u_mean)
    chunk = 4
    history: list[tuple[float, float]] = []
    # run until the lift amplitude stops growing, then record `periods` periods
    amplitude_before = 0.0
    for _ in range(200):
        window = [_drag_lift(sim.advance(chunk), u_mean, diameter) for _ in range(int(2 * period / chunk))]
        amplitude = max(abs(lift) for _, lift in window)
        if amplitude > 0.5 and abs(amplitude - amplitude_before) < 0.002 * amplitude:
            break
        amplitude_before = amplitude
    start = int(sim.time[0])
    for _ in range(int(periods * period / chunk)):
        history.append(_drag_lift(sim.advance(chunk), u_mean, diameter))
    drag, lift = np.array(history).T
    if not np.isfinite(lift).all():
        raise FloatingPointError(f"the run diverged (D = {diameter}, tau = {tau:.4f})")
    times = start + chunk * (np.arange(len(lift)) + 0.5)
    rising = np.flatnonzero((lift[:-1] < 0) & (lift[1:] >= 0))
    if len(rising) < 2:
        raise RuntimeError(f"no periodic shedding after {sim.time[0]} steps (D = {diameter})")
    crossings = times[rising] - chunk * lift[rising] / (lift[rising + 1] - lift[rising])  # linear interpolation
    frequency = (len(crossings) - 1) / (crossings[-1] - crossings[0])
    return Measured(
        float(frequency * diameter / u_mean),
        {"max_drag": float(drag.max()), "max_lift": float(lift.max()), "tau": tau, "steps": int(sim.time[0])},
    )
