"""LinguaFluid/CylinderWake-v0: the episode contract, the warm-up cache, the physics it reports, bad input."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import linguafluid  # noqa: F401  (registers the ids)
import numpy as np
import pytest
from linguafluid.sim.envs.cylinder import CONTROL_STEPS, XI_MAX, XI_MIN, CylinderWakeEnv, CylinderWakeVectorEnv


@pytest.fixture(scope="module")
def env() -> CylinderWakeEnv:
    return gym.make("LinguaFluid/CylinderWake-v0", render_mode="rgb_array").unwrapped


def test_episode_runs_thirty_steps_from_tU_over_D_2_1_to_3_6(env: CylinderWakeEnv) -> None:
    observation, info = env.reset(seed=0)
    assert info["time"] == pytest.approx(2.1) and observation.shape == (21,)
    for step in range(CONTROL_STEPS):
        observation, _, terminated, truncated, info = env.step(np.array([1.0], dtype=np.float32))
        assert not terminated and truncated == (step == CONTROL_STEPS - 1)
    assert info["time"] == pytest.approx(3.6)
    assert observation[-1] == pytest.approx(1.0 / XI_MAX)


def test_info_reports_coefficients_that_add_up(env: CylinderWakeEnv) -> None:
    env.reset()
    _, reward, _, _, info = env.step(np.array([3.0], dtype=np.float32))
    assert info["C_P"] == pytest.approx(info["C_P_body"] + info["C_P_control"])
    assert info["C_P"] == pytest.approx(info["forces"][:, 0].sum())
    assert reward == pytest.approx(-abs(info["C_P"]))
    assert info["xi"] == 3.0 and info["forces"].shape == (2, 2)
    assert 0.2 < info["C_P"] < 1.5  # a bluff body's drag: C_D = 2 C_P of order one


def test_spinning_the_control_cylinder_costs_power(env: CylinderWakeEnv) -> None:
    # at the bounds the fluid resists the spin either way, so the motor supplies power, and more the faster it spins
    # (at small |xi| the shear layer can turn the cylinder itself and the power dips slightly below zero)
    powers = {}
    for xi in (XI_MIN, XI_MAX / 2, XI_MAX):
        env.reset()
        for _ in range(3):
            _, _, _, _, info = env.step(np.array([xi], dtype=np.float32))
        powers[xi] = info["control_power"]
        assert np.sign(info["torque"]) == np.sign(xi)  # the fluid's torque opposes the spin (xi > 0 is clockwise)
    assert powers[XI_MAX] > powers[XI_MAX / 2] > 0 and powers[XI_MIN] > 0


def test_resets_start_from_the_same_cached_warm_up(env: CylinderWakeEnv, lbm_cache_dir: str) -> None:
    first, _ = env.reset()
    env.step(np.array([6.0], dtype=np.float32))
    again, _ = env.reset()
    np.testing.assert_array_equal(first, again)
    files = list(Path(lbm_cache_dir).glob("cylinder-wake-*.npz"))
    assert files, "the warm-up was not written to LF_LBM_CACHE_DIR"
    CylinderWakeEnv._warmups.clear()  # a new process: only the file remains
    fresh, _ = CylinderWakeEnv().reset()
    np.testing.assert_array_equal(first, fresh)


def test_a_torn_cache_file_is_recomputed(lbm_cache_dir: str) -> None:
    # The reference is computed here too: a file that an earlier test's worker process wrote once differed from
    # this process's own warm-up in the last float32 bits, and the claim is about recomputing, not about that.
    env = CylinderWakeEnv()
    cached = Path(lbm_cache_dir) / f"cylinder-wake-{env.batch.warmup_key(0.0)}.npz"
    cached.unlink(missing_ok=True)
    CylinderWakeEnv._warmups.clear()
    reference, _ = env.reset()
    cached.write_bytes(b"not an npz file")
    CylinderWakeEnv._warmups.clear()
    recomputed, _ = CylinderWakeEnv().reset()
    np.testing.assert_array_equal(reference, recomputed)
    with np.load(cached) as data:  # and the torn file is whole again
        assert data["g"].shape == env.sim.grid_shape


def test_xi0_option_starts_from_another_warm_up(env: CylinderWakeEnv) -> None:
    still, _ = env.reset()
    spun, info = env.reset(options={"xi0": 6.0})
    assert info["xi"] == 6.0 and spun[-1] == pytest.approx(1.0)
    assert not np.allclose(still[:-1], spun[:-1])  # the wake is different after a spun-up warm-up


def test_a_list_of_xi0_draws_each_episode_s_warm_up_from_the_seed(env: CylinderWakeEnv) -> None:
    """Training from more than one warm-up: with xi0 a list each reset draws one with the env's seeded generator,
    the vector env's env i as a single env seeded seed + i, and a reset's xi0 option still wins."""
    env.reset(options={"xi0": 6.0})  # both warm-ups computed (and cached) once
    single = gym.make("LinguaFluid/CylinderWake-v0", xi0=[0.0, 6.0]).unwrapped
    drawn = [single.reset(seed=3)[1]["xi"]] + [single.reset()[1]["xi"] for _ in range(11)]
    assert set(drawn) == {0.0, 6.0}  # seed 3 draws both (12 fair draws show one alone with a chance of 2 in 4,096)
    again = [single.reset(seed=3)[1]["xi"]] + [single.reset()[1]["xi"] for _ in range(11)]
    assert again == drawn  # the same seed, the same warm-ups
    assert single.reset(options={"xi0": 6.0})[1]["xi"] == 6.0
    assert single.xi0 == (0.0, 6.0) and env.xi0 == 0.0  # the attribute as given: the list, or the one rate
    vector = CylinderWakeVectorEnv(2, xi0=[0.0, 6.0])
    try:
        _, infos = vector.reset(seed=3)
        other = gym.make("LinguaFluid/CylinderWake-v0", xi0=[0.0, 6.0]).unwrapped
        assert list(infos["xi"]) == [drawn[0], other.reset(seed=4)[1]["xi"]]
    finally:
        vector.close()
    for bad in ([], [0.0, 7.0], "06"):
        with pytest.raises(ValueError, match="xi0"):
            CylinderWakeEnv(xi0=bad)


def test_bad_input_is_refused(env: CylinderWakeEnv) -> None:
    env.reset()
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan], dtype=np.float32))
    with pytest.raises(ValueError, match="xi0"):
        CylinderWakeEnv(xi0=7.0)
    with pytest.raises(ValueError, match="xi0"):
        env.reset(options={"xi0": float("inf")})
    _, _, _, _, info = env.step(np.array([100.0], dtype=np.float32))
    assert info["xi"] == XI_MAX  # out-of-range actions are clipped to the box, as Box spaces imply
    _, _, _, _, info = env.step(np.array([-100.0], dtype=np.float32))
    assert info["xi"] == XI_MIN


def test_render_draws_vorticity_and_bodies(env: CylinderWakeEnv) -> None:
    env.reset()
    env.step(np.array([0.0], dtype=np.float32))
    image = env.render()
    assert image.shape == (288, 768, 3) and image.dtype == np.uint8
    solid = env.sim.solid[::-1]
    assert (image[solid] == 90).all()
    fluid = image[~solid].astype(int)
    assert (np.abs(fluid[:, 0] - fluid[:, 2]) > 60).any()  # some strongly red or blue (vortical) pixels


def test_v1_is_the_geometry_study_choice_with_authority_over_the_whole_range() -> None:
    from linguafluid.sim.physics.lbm.flows import WakeGeometry
    from linguafluid.sim.tasks.cylinder import geometry

    assert gym.make("LinguaFluid/CylinderWake-v0").unwrapped.geometry == WakeGeometry()  # v0 unchanged
    env = gym.make("LinguaFluid/CylinderWake-v1").unwrapped
    assert env.geometry == geometry("v1") and env.geometry.collision == "regularized"
    tail = {}
    for xi in (0.0, XI_MAX):  # XI_MAX: TRT diverges there at this placement; the regularized collision holds
        env.reset()
        infos = [env.step(np.array([xi], dtype=np.float32))[4] for _ in range(CONTROL_STEPS)]
        tail[xi] = np.mean([info["C_P"] for info in infos[-10:]])
    assert 0.9 < tail[0.0] < 1.3  # measured 1.11 (docs/results/cylinder-geometry.md)
    assert tail[XI_MAX] < 0.5 * tail[0.0]  # the control halves the drag at least (measured 0.34)
