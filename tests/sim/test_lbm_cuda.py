"""The CUDA kernels (Simulation(backend="cuda")) against the numpy reference, on numba's CUDA simulator: every
edge kind, moving bodies, both collisions, state carried between calls, batches, and device-to-device state
hand-over. Grids are small: the simulator runs each GPU thread in Python."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from linguafluid.sim.envs.cylinder import CylinderWakeEnv
from linguafluid.sim.physics.lbm import Simulation, flows
from linguafluid.sim.physics.lbm.flows import WakeGeometry

BACKENDS = ("numba", "cuda")  # numba first: it computes the warm-up both envs start from


def _tiny_wake() -> tuple[flows.Flow, float]:
    geometry = flows.WakeGeometry(diameter=8, length=6, height=3, base_x=2, control_diameter=0.34)
    return geometry.flow(), geometry.tau


CASES = {
    "wake: inlet, outlet, sponge, free-slip, spinning body": lambda: (*_tiny_wake(), [[0.0, -0.004]]),
    "lid-driven box: moving and fixed walls": lambda: (flows.lid_driven_box(10, 0.05), 0.6, None),
    "shear wave: periodic": lambda: (flows.shear_wave(8, 0.02), 0.55, None),
    "Taylor-Couette: curved walls inside and out": lambda: (flows.taylor_couette(6, 3), 0.7, [[0.002, 0.0]]),
}
INTERIOR = np.s_[:, :, 1:-1, 1:-1]


@pytest.mark.parametrize("case", sorted(CASES))
def test_cuda_kernels_match_the_numpy_reference(case: str) -> None:
    flow, tau, spin = CASES[case]()
    collision = "regularized" if case.startswith("wake") else "trt"
    gpu = Simulation(flow, tau, backend="cuda", collision=collision)
    reference = Simulation(flow, tau, backend="numpy", collision=collision)
    for _ in range(2):  # state carried between calls on the device (outlet memory, spin ramps) must agree too
        forces = [sim.advance(3, spin=spin, ramp_steps=2) for sim in (gpu, reference)]
    assert np.isfinite(gpu.g).all()
    np.testing.assert_allclose(gpu.g[INTERIOR], reference.g[INTERIOR], rtol=0, atol=1e-5)
    np.testing.assert_allclose(forces[0], forces[1], rtol=0, atol=1e-4)
    assert not np.array_equal(gpu.g, Simulation(flow, tau).g)  # it moved


def test_cuda_batches_probes_and_device_to_device_hand_over() -> None:
    flow, tau = _tiny_wake()
    batch = Simulation(flow, tau, n_envs=2, backend="cuda")
    single = Simulation(flow, tau, backend="cuda")
    cpu = Simulation(flow, tau)
    spins = [[0.0, 0.0], [0.0, -0.004]]
    forces = batch.advance(4, spin=spins, ramp_steps=2)
    alone = cpu.advance(4, spin=[spins[1]], ramp_steps=2)
    np.testing.assert_allclose(forces[1], alone[0], atol=1e-4)
    rows, columns = np.array([3, 5, 7]), np.array([30, 31, 40])
    on_device = batch.probe_density(1, rows, columns)  # read on the device: the grid stays there
    assert batch.state_on_device
    np.testing.assert_allclose(on_device, cpu.probe_density(0, rows, columns), atol=1e-5)
    single.load(0, batch.view(1))  # device to device
    single.spin[0] = batch.spin[1]
    np.testing.assert_allclose(single.g[0], cpu.g[0], atol=1e-5)
    np.testing.assert_allclose(single.advance(2)[0], cpu.advance(2)[0], atol=1e-4)  # and it goes on from there


def test_a_cylinder_control_step_on_the_cuda_backend_matches_numbas() -> None:
    """The env on the device against the env on the CPU: the same warm-up (numba's, computed first and shared),
    then two control steps at different rates: the same probes, reward and drag (Re = 40: at 8 cells a
    diameter Re = 500 diverges)."""
    geometry = WakeGeometry(diameter=8, length=6, height=3, base_x=2, control_diameter=0.34, reynolds=40.0)
    envs = {backend: CylinderWakeEnv(geometry=geometry, backend=backend, control_interval=0.02) for backend in BACKENDS}
    starts = [envs[backend].reset(seed=0)[0] for backend in BACKENDS]
    np.testing.assert_allclose(starts[1], starts[0], rtol=0, atol=1e-3)
    for xi in (3.0, -2.0):
        steps = [envs[backend].step(np.array([xi], np.float32)) for backend in BACKENDS]
        (cpu_obs, cpu_reward, *_, cpu_info), (gpu_obs, gpu_reward, *_, gpu_info) = steps
        np.testing.assert_allclose(gpu_obs, cpu_obs, rtol=0, atol=1e-3)  # pressure coefficients, from float32 rho
        assert gpu_reward == pytest.approx(cpu_reward, abs=1e-4) and gpu_info["xi"] == cpu_info["xi"] == xi
    assert not np.allclose(cpu_obs, starts[0])  # the flow moved
    assert envs["cuda"].batch.sim.state_on_device
    with pytest.raises(ValueError, match="backend"):
        gym.make("LinguaFluid/CylinderWake-v2", backend="opencl")
