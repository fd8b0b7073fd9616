"""1D viscous Burgers equation on a periodic domain, batched: u_t + u u_x - nu u_xx = a(x, t).

Faithful to controlgym's Burgers environment at its defaults (the paper's Burgers task):
- Fourier pseudo-spectral in space on n = 256 points, x_j = j / n, domain length 1;
- ETDRK4 in time (Kassam & Trefethen 2005), phi-function coefficients by a contour integral over M = 32 points;
- nonlinear term -1/2 i k FFT(u^2), dealiased by the 3/2 rule exactly as controlgym does it (irfft to 3n/2
  points, square, rfft, truncate); the forcing enters the nonlinear part in Fourier space and is held constant
  over a control interval (50 internal steps of 0.001 = 0.05).

Real FFTs along the last axis advance B independent states in one call: `state` has shape (B, n).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np


@dataclass(frozen=True)
class BurgersConfig:
    n_state: int = 256
    n_actuators: int = 8
    n_observations: int = 10
    viscosity: float = 0.001
    internal_dt: float = 0.001
    control_dt: float = 0.05
    actuator_width: float = 0.1  # fraction of the domain covered by each actuator
    contour_points: int = 32

    @property
    def substeps(self) -> int:
        steps = round(self.control_dt / self.internal_dt)
        if not np.isclose(steps * self.internal_dt, self.control_dt):
            raise ValueError("control_dt must be a whole multiple of internal_dt")
        return steps


def actuator_indices(n_state: int, n_actuators: int, width: float) -> list[np.ndarray]:
    """Grid indices under each rectangular actuator, as controlgym places them.

    Centres sit at int((0.5 + i) * spacing), spacing = n_state // n_actuators, and each actuator covers
    [centre - w/2, centre + w/2) with w = width * n_state, bounds truncated to ints (n = 256: 3+32i .. 27+32i).
    """
    spacing = n_state // n_actuators
    half = width * n_state / 2
    indices = []
    for i in range(n_actuators):
        centre = int((0.5 + i) * spacing)
        indices.append(np.arange(int(centre - half), int(centre + half)) % n_state)
    return indices


def actuator_shapes(config: BurgersConfig) -> np.ndarray:
    """(n_actuators, n_state) indicator functions of height 1."""
    shapes = np.zeros((config.n_actuators, config.n_state))
    for row, idx in enumerate(actuator_indices(config.n_state, config.n_actuators, config.actuator_width)):
        shapes[row, idx] = 1.0
    return shapes


def observation_indices(config: BurgersConfig) -> np.ndarray:
    """Sensor positions: grid indices k * (n_state // n_observations)."""
    return np.arange(config.n_observations) * (config.n_state // config.n_observations)


def initial_condition(config: BurgersConfig, rng: np.random.Generator) -> np.ndarray:
    """u0 = A sech((x - 0.5) / s), A = 1 + U(-0.1, 0.1), s = 0.05 + U(-0.01, 0.01)."""
    amplitude = 1.0 + rng.uniform(-0.1, 0.1)
    width = 0.05 + rng.uniform(-0.01, 0.01)
    x = np.arange(config.n_state) / config.n_state
    return amplitude / np.cosh((x - 0.5) / width)


def etdrk4_coefficients(linear: np.ndarray, h: float, contour_points: int) -> dict[str, np.ndarray]:
    """E, E2, Q, f1, f2, f3 of Kassam & Trefethen (2005), eq. (2.5) and their contour-integral evaluation."""
    roots = np.exp(1j * np.pi * (np.arange(1, contour_points + 1) - 0.5) / contour_points)
    lr = h * linear[:, None] + roots[None, :]
    return {
        "E": np.exp(h * linear),
        "E2": np.exp(h * linear / 2),
        "Q": h * np.real(np.mean((np.exp(lr / 2) - 1) / lr, axis=1)),
        "f1": h * np.real(np.mean((-4 - lr + np.exp(lr) * (4 - 3 * lr + lr**2)) / lr**3, axis=1)),
        "f2": h * np.real(np.mean((2 + lr + np.exp(lr) * (lr - 2)) / lr**3, axis=1)),
        "f3": h * np.real(np.mean((-4 - 3 * lr - lr**2 + np.exp(lr) * (4 - lr)) / lr**3, axis=1)),
    }


def _fft_gufuncs():
    """numpy's pocketfft gufuncs, the kernels behind np.fft minus its Python wrapper (about 2x per call at n = 384).

    The solver makes 400 small transforms per env step, so the wrapper's overhead would dominate; where a numpy
    build lacks the private module, the public functions (same kernels) are used instead.
    """
    try:
        from numpy.fft import _pocketfft_umath as kernels

        def irfft_into(v: np.ndarray, out: np.ndarray) -> None:
            kernels.irfft(v, 1.0 / out.shape[-1], out=out)

        def rfft_into(u: np.ndarray, out: np.ndarray) -> None:
            kernels.rfft_n_even(u, 1.0, out=out)

    except (ImportError, AttributeError):

        def irfft_into(v: np.ndarray, out: np.ndarray) -> None:
            out[...] = np.fft.irfft(v, n=out.shape[-1], axis=-1)

        def rfft_into(u: np.ndarray, out: np.ndarray) -> None:
            out[...] = np.fft.rfft(u, axis=-1)

    return irfft_into, rfft_into


_irfft_into, _rfft_into = _fft_gufuncs()


# Fused ETDRK4 stages: one pass over the (B, modes) arrays instead of a numpy temporary per operator.
@numba.njit(cache=True)
def _nonlinear_finish(w: np.ndarray, factor: np.ndarray, forcing: np.ndarray, out: np.ndarray) -> None:
    for b in range(out.shape[0]):
        for j in range(out.shape[1]):
            out[b, j] = factor[j] * w[b, j] + forcing[b, j]


@numba.njit(cache=True)
def _stage_ab(v: np.ndarray, n: np.ndarray, e2: np.ndarray, q: np.ndarray, out: np.ndarray) -> None:
    for b in range(v.shape[0]):
        for j in range(v.shape[1]):
            out[b, j] = e2[j] * v[b, j] + q[j] * n[b, j]


@numba.njit(cache=True)
def _stage_c(a: np.ndarray, nb: np.ndarray, nv: np.ndarray, e2: np.ndarray, q: np.ndarray, out: np.ndarray) -> None:
    for b in range(a.shape[0]):
        for j in range(a.shape[1]):
            out[b, j] = e2[j] * a[b, j] + q[j] * (2.0 * nb[b, j] - nv[b, j])


@numba.njit(cache=True)
def _update(
    v: np.ndarray,
    nv: np.ndarray,
    na: np.ndarray,
    nb: np.ndarray,
    nc: np.ndarray,
    e: np.ndarray,
    f1: np.ndarray,
    f2: np.ndarray,
    f3: np.ndarray,
) -> None:
    for b in range(v.shape[0]):
        for j in range(v.shape[1]):
            v[b, j] = e[j] * v[b, j] + nv[b, j] * f1[j] + 2.0 * (na[b, j] + nb[b, j]) * f2[j] + nc[b, j] * f3[j]


@dataclass
class BurgersSolver:
    """Advances a batch of Burgers states: `step(u, action) -> u`, u of shape (B, n_state)."""

    config: BurgersConfig = field(default_factory=BurgersConfig)
    internal_dt: float | None = None  # overrides config.internal_dt (convergence studies)

    def __post_init__(self) -> None:
        c = self.config
        if c.n_state % 2:
            raise ValueError("n_state must be even")
        self.h = self.internal_dt or c.internal_dt
        self.n = c.n_state
        self.n_padded = 3 * c.n_state // 2
        self.modes = self.n // 2 + 1
        wavenumbers = 2 * np.pi * np.arange(self.modes)  # domain length 1, as controlgym's rfftfreq * 2 pi
        coeffs = etdrk4_coefficients(-c.viscosity * wavenumbers**2, self.h, c.contour_points)
        self.E, self.E2, self.Q = coeffs["E"], coeffs["E2"], coeffs["Q"]
        self.f1, self.f2, self.f3 = coeffs["f1"], coeffs["f2"], coeffs["f3"]
        # controlgym: -1/2 i k (2/3) rfft((3/2 irfft(v, 3n/2))^2)[:modes]; the 3/2 factors fold into one constant.
        pad_scale = self.n_padded / self.n
        self.nonlinear_factor = -0.5j * wavenumbers * pad_scale
        self.actuators = actuator_shapes(c)
        self.actuator_modes = np.fft.rfft(self.actuators, axis=-1)  # (n_actuators, modes)

    def advance_spectral(self, v: np.ndarray, forcing_hat: np.ndarray, steps: int) -> np.ndarray:
        """`steps` ETDRK4 steps of the spectral states v (B, modes) under a constant forcing."""
        v = np.array(v, dtype=complex, order="C")
        forcing_hat = np.ascontiguousarray(forcing_hat, dtype=complex)
        batch = v.shape[0]
        nv, na, nb, nc, a, b, c = (np.empty_like(v) for _ in range(7))
        physical = np.empty((batch, self.n_padded))
        spectrum = np.empty((batch, self.n_padded // 2 + 1), dtype=complex)
        factor, modes = self.nonlinear_factor, self.modes

        def nonlinear(x: np.ndarray, out: np.ndarray) -> None:
            # irfft zero-pads the missing high modes; the scale of u on the padded grid is folded into `factor`
            _irfft_into(x, physical)
            np.multiply(physical, physical, out=physical)
            _rfft_into(physical, spectrum)
            _nonlinear_finish(spectrum[:, :modes], factor, forcing_hat, out)

        for _ in range(steps):
            nonlinear(v, nv)
            _stage_ab(v, nv, self.E2, self.Q, a)
            nonlinear(a, na)
            _stage_ab(v, na, self.E2, self.Q, b)
            nonlinear(b, nb)
            _stage_c(a, nb, nv, self.E2, self.Q, c)
            nonlinear(c, nc)
            _update(v, nv, na, nb, nc, self.E, self.f1, self.f2, self.f3)
        return v

    def step(self, u: np.ndarray, action: np.ndarray, steps: int | None = None) -> np.ndarray:
        """Advance states u (B, n) by one control interval under actions (B, n_actuators), held constant."""
        u = np.atleast_2d(u)
        # einsum's own loop, not BLAS: BLAS picks gemv or gemm by batch size and they sum in different orders, so a
        # row's forcing would change in its last bits with the batch around it (einsum: the same at any size)
        forcing_hat = np.einsum("bk,km->bm", np.atleast_2d(action), self.actuator_modes)
        v = np.fft.rfft(u, axis=-1)
        v = self.advance_spectral(v, forcing_hat, self.config.substeps if steps is None else steps)
        return np.fft.irfft(v, n=self.n, axis=-1)


def observe(u: np.ndarray, config: BurgersConfig) -> np.ndarray:
    """Point samples of the field at the sensor positions, (B, n_observations)."""
    return np.atleast_2d(u)[:, observation_indices(config)]


def observation_l2(observation: np.ndarray) -> np.ndarray:
    """The paper's physical metric: ||obs||_2 over the sensors (its baseline reward is minus this)."""
    return np.linalg.norm(np.atleast_2d(observation), axis=-1)


def field_l2(u: np.ndarray) -> np.ndarray:
    """Discrete L2 norm of the whole field, sqrt(mean(u^2)) (root-mean-square over the domain)."""
    return np.sqrt(np.mean(np.atleast_2d(u) ** 2, axis=-1))
