"""Burgers env-step speed, side by side in one run:

(1) a straightforward numpy ETDRK4 loop of the same solver: controlgym's step, transcribed (one env);
(2) our core, one env per call;
(3) our batched core, B = 16 envs per call, per env-step.

Usage: python bench/burgers.py [--steps 40]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import save_results
from linguafluid.sim.physics.burgers import BurgersConfig, BurgersSolver, actuator_shapes, etdrk4_coefficients


class StraightforwardBurgers:
    """controlgym's Burgers step, transcribed: np.fft calls, ETDRK4 coefficients rebuilt every step, the forcing
    transformed inside every nonlinear evaluation, one env at a time."""

    def __init__(self, config: BurgersConfig) -> None:
        self.config = config
        self.wavenumbers = np.fft.rfftfreq(config.n_state, 1.0 / config.n_state) * 2 * np.pi
        self.control_sup = actuator_shapes(config).T  # (n_state, n_actuators), as controlgym stores it

    def nonlinear(self, state_fourier: np.ndarray, action: np.ndarray) -> np.ndarray:
        aa_factor = 3 / 2
        aa_state = aa_factor * np.fft.irfft(state_fourier, n=int(self.config.n_state * aa_factor))
        return (
            -0.5j * self.wavenumbers * (1 / aa_factor) * np.fft.rfft(aa_state**2)[0 : self.config.n_state // 2 + 1]
        ) + (np.fft.rfft(self.control_sup, axis=0) @ action)

    def step(self, u: np.ndarray, action: np.ndarray) -> np.ndarray:
        linear = -self.config.viscosity * self.wavenumbers**2
        c = etdrk4_coefficients(linear, self.config.internal_dt, self.config.contour_points)
        v = np.fft.rfft(u)
        for _ in range(self.config.substeps):
            nv = self.nonlinear(v, action)
            a = c["E2"] * v + c["Q"] * nv
            na = self.nonlinear(a, action)
            b = c["E2"] * v + c["Q"] * na
            nb = self.nonlinear(b, action)
            cc = c["E2"] * a + c["Q"] * (2 * nb - nv)
            nc = self.nonlinear(cc, action)
            v = c["E"] * v + nv * c["f1"] + 2 * (na + nb) * c["f2"] + nc * c["f3"]
        return np.fft.irfft(v)


def rate(step, steps: int, batch: int) -> float:
    step()
    start = time.perf_counter()
    for _ in range(steps):
        step()
    return steps * batch / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=40)
    parser.add_argument("--json", type=Path, default=Path("bench/results/burgers.json"))
    args = parser.parse_args()
    config = BurgersConfig()
    rng = np.random.default_rng(0)
    x = np.arange(config.n_state) / config.n_state
    u = 1.0 / np.cosh((x - 0.5) / 0.05)
    action = rng.uniform(-1, 1, (1, config.n_actuators))
    naive = StraightforwardBurgers(config)
    ours = BurgersSolver(config)
    np.testing.assert_allclose(naive.step(u, action[0]), ours.step(u, action)[0], atol=1e-10)  # same solver
    batch = 16
    states = np.repeat(u[None, :], batch, axis=0)
    actions = rng.uniform(-1, 1, (batch, config.n_actuators))
    results = {
        "straightforward_env_steps_per_s": rate(lambda: naive.step(u, action[0]), args.steps, 1),
        "ours_single_env_steps_per_s": rate(lambda: ours.step(u, action), args.steps, 1),
        "ours_batched16_env_steps_per_s": rate(lambda: ours.step(states, actions), args.steps, batch),
    }
    base = results["straightforward_env_steps_per_s"]
    print(f"straightforward numpy loop:  {base:8.1f} env-steps/s   ({1000 / base:.2f} ms/step)")
    print(
        f"ours, one env:               {results['ours_single_env_steps_per_s']:8.1f} env-steps/s   "
        f"{results['ours_single_env_steps_per_s'] / base:5.2f}x   target >= 3x"
    )
    print(
        f"ours, batched B = {batch}:        {results['ours_batched16_env_steps_per_s']:8.1f} env-steps/s   "
        f"{results['ours_batched16_env_steps_per_s'] / base:5.2f}x   target >= 10x"
    )
    save_results(args.json, **results)


if __name__ == "__main__":
    main()
