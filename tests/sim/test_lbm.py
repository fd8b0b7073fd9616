"""The LBM solver: lattice invariants, the fused kernels against the numpy reference, and short versions of the
validation cases (the full-size ones run from bench/lbm_validation.py)."""

from __future__ import annotations

import numpy as np
import pytest
from linguafluid.sim.physics.lbm import TRT, Simulation, flows, validation
from linguafluid.sim.physics.lbm.collision import collide
from linguafluid.sim.physics.lbm.equilibrium import equilibrium, moments
from linguafluid.sim.physics.lbm.lattice import CS2, CX, CY, MIRROR_Y, OPPOSITE, C, W


def test_lattice_moments_are_isotropic() -> None:
    assert W.sum() == pytest.approx(1.0)
    np.testing.assert_allclose(W @ C, 0.0, atol=1e-15)
    np.testing.assert_allclose(np.einsum("i,ia,ib->ab", W, C, C), CS2 * np.eye(2), atol=1e-15)
    np.testing.assert_array_equal(C[OPPOSITE], -C)
    np.testing.assert_array_equal(C[MIRROR_Y], C * [1, -1])


def test_equilibrium_has_the_requested_moments() -> None:
    rng = np.random.default_rng(0)
    delta_rho, ux, uy = rng.normal(0, 0.01, 50), rng.normal(0, 0.05, 50), rng.normal(0, 0.05, 50)
    for got, want in zip(moments(equilibrium(delta_rho, ux, uy)), (delta_rho, ux, uy), strict=True):
        np.testing.assert_allclose(got, want, atol=1e-14)


def test_trt_conserves_mass_and_momentum() -> None:
    rng = np.random.default_rng(1)
    g = equilibrium(np.zeros(40), rng.normal(0, 0.05, 40), rng.normal(0, 0.05, 40)) + rng.normal(0, 1e-3, (9, 40))
    trt = TRT(0.51)
    after = collide(g, trt.omega_plus, trt.omega_minus)
    for got, want in zip(moments(after), moments(g), strict=True):
        np.testing.assert_allclose(got, want, atol=1e-14)


def test_regularized_collision_conserves_mass_and_momentum_and_relaxes_the_stress() -> None:
    rng = np.random.default_rng(2)
    g = equilibrium(np.zeros(40), rng.normal(0, 0.05, 40), rng.normal(0, 0.05, 40)) + rng.normal(0, 1e-3, (9, 40))
    omega = 1 / 0.51
    after = collide(g, omega, 1.0, regularized=True)
    for got, want in zip(moments(after), moments(g), strict=True):
        np.testing.assert_allclose(got, want, atol=1e-14)

    def stress_and_ghosts(h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        neq = h - equilibrium(*moments(h))
        stress = np.stack([np.tensordot(a * b, neq, axes=1) for a, b in ((CX, CX), (CY, CY), (CX, CY))])
        return stress, np.tensordot(CX * CX * CY, neq, axes=1)  # a third-order (odd) moment

    (stress_before, ghost_before), (stress_after, ghost_after) = stress_and_ghosts(g), stress_and_ghosts(after)
    np.testing.assert_allclose(stress_after, (1 - omega) * stress_before, atol=1e-14)
    assert np.abs(ghost_before).max() > 1e-4 and np.abs(ghost_after).max() < 1e-14  # ghosts filtered out
    assert not np.allclose(after, collide(g, omega, TRT(0.51).omega_minus))  # a different operator than TRT


def test_trt_magic_parameter_sets_omega_minus() -> None:
    trt = TRT(0.52, magic=0.25)
    assert (1 / trt.omega_plus - 0.5) * (1 / trt.omega_minus - 0.5) == pytest.approx(0.25)
    with pytest.raises(ValueError, match="tau must exceed"):
        TRT(0.5)


def _small_wake() -> flows.Flow:
    geometry = flows.WakeGeometry(diameter=12, length=8, height=4, base_x=2, control_diameter=0.34)
    return geometry.flow(), geometry.tau


CASES = {
    "wake: inlet, outlet, sponge, free-slip, spinning body": lambda: (*_small_wake(), [[0.0, -0.004]]),
    "lid-driven box: moving and fixed walls": lambda: (flows.lid_driven_box(24, 0.05), 0.6, None),
    "shear wave: periodic": lambda: (flows.shear_wave(16, 0.02), 0.55, None),
    "Taylor-Couette: curved walls inside and out": lambda: (flows.taylor_couette(10, 5), 0.7, [[0.002, 0.0]]),
    "Schaefer-Turek: parabolic inlet, channel walls": lambda: (flows.schafer_turek(6, 100, 0.05)[0], 0.53, None),
}


@pytest.mark.parametrize("collision", ["trt", "regularized"])
@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize(("dtype", "tolerance"), [(np.float64, 1e-12), (np.float32, 1e-5)])
def test_fused_kernels_match_the_numpy_reference(case: str, dtype: type, tolerance: float, collision: str) -> None:
    flow, tau, spin = CASES[case]()
    fused = Simulation(flow, tau, dtype=dtype, collision=collision)
    reference = Simulation(flow, tau, dtype=dtype, backend="numpy", collision=collision)
    for _ in range(3):  # several calls: state carried between them (outlet memory, spin ramps) must agree too
        forces = [sim.advance(100, spin=spin, ramp_steps=20) for sim in (fused, reference)]
    interior = np.s_[:, :, 1:-1, 1:-1]
    assert np.isfinite(fused.g).all()
    np.testing.assert_allclose(fused.g[interior], reference.g[interior], rtol=0, atol=tolerance)
    np.testing.assert_allclose(forces[0], forces[1], rtol=0, atol=100 * tolerance)


def test_batched_envs_advance_independently() -> None:
    flow, tau = _small_wake()
    batch = Simulation(flow, tau, n_envs=2)
    single = Simulation(flow, tau)
    forces = batch.advance(80, spin=[[0.0, 0.0], [0.0, -0.004]], ramp_steps=10)
    alone = single.advance(80, spin=[[0.0, -0.004]], ramp_steps=10)
    np.testing.assert_array_equal(batch.g[1], single.g[0])
    np.testing.assert_array_equal(forces[1], alone[0])
    assert not np.array_equal(batch.g[0], batch.g[1])


def test_bad_arguments_are_refused() -> None:
    flow = flows.shear_wave(8, 0.01)
    with pytest.raises(ValueError, match="dtype"):
        Simulation(flow, 0.6, dtype=np.int32)
    with pytest.raises(ValueError, match="backend"):
        Simulation(flow, 0.6, backend="opencl")
    sim = Simulation(flow, 0.6)
    with pytest.raises(ValueError, match="n_steps"):
        sim.advance(0)
    with pytest.raises(ValueError, match="does not fit"):
        sim.load(0, Simulation(flows.shear_wave(10, 0.01), 0.6).state())


def test_poiseuille_viscosity_from_the_pressure_gradient() -> None:
    measured = validation.poiseuille_viscosity(height=20)
    assert measured.value == pytest.approx(1.0, abs=0.01)
    assert measured.detail["profile_error"] < 0.01


@pytest.mark.parametrize("collision", ["trt", "regularized"])
def test_decaying_shear_wave_gives_the_viscosity_of_tau(collision: str) -> None:
    measured = validation.shear_wave_viscosity(n=32, collision=collision)
    assert measured.value == pytest.approx(1.0, abs=0.01)


def test_closed_box_conserves_mass() -> None:
    measured = validation.closed_box_mass_drift(n=48, steps=3000)
    assert measured.value < 1e-6
    assert measured.detail["max_speed_over_lid"] > 0.5  # the lid really drove a flow


def test_taylor_couette_converges_at_second_order_with_the_right_torque() -> None:
    coarse, fine = validation.taylor_couette_error(8), validation.taylor_couette_error(32)
    order = np.log2(coarse.value / fine.value) / 2
    assert order > 1.7, (coarse.value, fine.value)
    assert fine.value < 0.005
    assert fine.detail["torque_ratio"] == pytest.approx(1.0, abs=0.01)


def test_schafer_turek_steady_drag_on_a_coarse_grid() -> None:
    measured = validation.schafer_turek_steady(diameter=10)
    assert measured.value == pytest.approx(5.58, rel=0.05)  # 3% at D = 20 and finer (bench/lbm_validation.py)
    assert abs(measured.detail["lift"]) < 0.05


def test_schafer_turek_shedding() -> None:
    # D = 20 is the coarsest grid that stays stable at tau = 0.53 (the inlet/wall corner diverges below it)
    measured = validation.schafer_turek_unsteady(diameter=20, periods=4)
    assert measured.value == pytest.approx(0.30, rel=0.03)
    assert measured.detail["max_drag"] == pytest.approx(3.23, rel=0.03)


def test_schafer_turek_shedding_with_the_regularized_collision() -> None:
    measured = validation.schafer_turek_unsteady(diameter=20, periods=4, collision="regularized")
    assert measured.value == pytest.approx(0.30, rel=0.03)
    assert measured.detail["max_drag"] == pytest.approx(3.23, rel=0.03)


@pytest.mark.slow
def test_schafer_turek_benchmarks_at_full_resolution() -> None:
    steady = validation.schafer_turek_steady(diameter=40)
    unsteady = validation.schafer_turek_unsteady(diameter=40)
    assert steady.value == pytest.approx(5.58, rel=0.03)
    assert unsteady.value == pytest.approx(0.30, rel=0.03)
    assert unsteady.detail["max_drag"] == pytest.approx(3.23, rel=0.03)
