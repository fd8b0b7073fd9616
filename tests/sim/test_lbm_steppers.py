"""The LBM backends' shared pieces: one constants table, one spin ramp, one stepper per backend."""

from __future__ import annotations

import numpy as np
import pytest
from linguafluid.sim.physics.lbm import Simulation, kernel_collision, kernels, steppers
from linguafluid.sim.physics.lbm.flows import WakeGeometry


def test_the_constants_table_lays_out_every_entry_once_and_in_order() -> None:
    far = np.linspace(0.1, 0.9, 9)
    k = kernel_collision.constants(np.dtype(np.float64), far, regularized=True)
    assert len(k) == kernel_collision.K_SIZE == sum(length for _, length, _ in kernel_collision.K_LAYOUT)
    covered = np.zeros(kernel_collision.K_SIZE, dtype=int)
    for name, length, _ in kernel_collision.K_LAYOUT:
        covered[kernel_collision.K_OFFSET[name] : kernel_collision.K_OFFSET[name] + length] += 1
    assert covered.tolist() == [1] * kernel_collision.K_SIZE
    np.testing.assert_array_equal(k[kernel_collision.K_FAR : kernel_collision.K_FAR + 9], far)
    assert k[kernel_collision.K_REGULARIZED] == 1.0 and k[kernel_collision.K_THREE] == 3.0
    assert k[kernel_collision.K_QUARTER] == 0.25
    np.testing.assert_array_equal(k[kernel_collision.K_CY : kernel_collision.K_CY + 9], [0, 0, 1, 0, -1, 1, 1, -1, -1])


@pytest.mark.parametrize("ramp_steps", [0, 1, 12])
def test_the_spin_ramp_is_linear_then_holds(ramp_steps: int) -> None:
    blends = [kernels.ramp_blend(step, ramp_steps) for step in range(20)]
    expected = [min(1.0, (step + 1) / max(ramp_steps, 1)) for step in range(20)]
    assert blends == expected and blends[-1] == 1.0
    spin = np.empty(2)
    kernels.spin_at(np.array([0.0, -1.0]), np.array([4.0, 1.0]), 0.25, spin)
    assert spin.tolist() == [1.0, -0.5]


def test_each_backend_gets_its_stepper_once() -> None:
    geometry = WakeGeometry()
    for backend, kind in (("numba", steppers.NumbaStepper), ("numpy", steppers.NumpyStepper)):
        sim = Simulation(geometry.flow(), geometry.tau, backend=backend)
        assert type(sim.stepper) is kind and sim.scheme.k is sim.stepper.scheme.k
        assert not sim.state_on_device
    with pytest.raises(ValueError, match="backend must be one of numba, numpy, cuda"):
        Simulation(geometry.flow(), geometry.tau, backend="opencl")


def test_the_cuda_port_compiles_every_named_helper() -> None:
    """cuda.py recompiles kernels.DEVICE_HELPERS by object, so a renamed helper cannot drop out unnoticed."""
    names = [helper.__name__ for helper in kernels.DEVICE_HELPERS]
    assert len(set(names)) == len(names) and all(not name.startswith("_") for name in names)
    assert all(getattr(kernels, name) is helper for name, helper in zip(names, kernels.DEVICE_HELPERS, strict=True))
