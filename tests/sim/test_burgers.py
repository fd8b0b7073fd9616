"""Burgers: invariants, analytic decay, ETDRK4's order, the controlgym layout, and the env contract."""

from __future__ import annotations

import gymnasium as gym
import linguafluid  # noqa: F401  (importing it registers the ids)
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from linguafluid.sim.physics.burgers import (
    BurgersConfig,
    BurgersSolver,
    actuator_indices,
    initial_condition,
    observation_indices,
)

CONFIG = BurgersConfig()


def pulse(seed: int = 0) -> np.ndarray:
    return initial_condition(CONFIG, np.random.default_rng(seed))


def test_layout_matches_controlgym() -> None:
    for i, idx in enumerate(actuator_indices(256, 8, 0.1)):
        np.testing.assert_array_equal(idx, np.arange(3 + 32 * i, 28 + 32 * i))
    np.testing.assert_array_equal(observation_indices(CONFIG), np.arange(10) * 25)
    assert CONFIG.substeps == 50


def test_unforced_mean_is_conserved_and_energy_decays() -> None:
    solver = BurgersSolver(CONFIG)
    u = pulse()
    mean0, energies = u.mean(), [np.sum(u**2)]
    for _ in range(40):
        u = solver.step(u, np.zeros((1, 8)))[0]
        assert abs(u.mean() - mean0) < 1e-10
        energies.append(np.sum(u**2))
    assert np.all(np.diff(energies) < 0)
    assert energies[-1] < 0.99 * energies[0]


def test_small_fourier_mode_decays_as_pure_diffusion() -> None:
    solver = BurgersSolver(CONFIG)
    x = np.arange(256) / 256
    mode, amplitude = 3, 1e-9
    u = amplitude * np.cos(2 * np.pi * mode * x)
    steps = 20
    for _ in range(steps):
        u = solver.step(u, np.zeros((1, 8)))[0]
    t = steps * CONFIG.control_dt
    expected = amplitude * np.exp(-CONFIG.viscosity * (2 * np.pi * mode) ** 2 * t) * np.cos(2 * np.pi * mode * x)
    assert np.max(np.abs(u - expected)) / amplitude < 1e-8


def test_etdrk4_is_fourth_order() -> None:
    u0 = pulse(3)
    forcing = np.zeros((1, 8))
    total_time = 0.1

    def solve(h: float) -> np.ndarray:
        solver = BurgersSolver(CONFIG, internal_dt=h)
        return solver.step(u0, forcing, steps=round(total_time / h))[0]

    reference = solve(0.0001)
    errors = [np.max(np.abs(solve(h) - reference)) for h in (0.002, 0.001, 0.0005)]
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert all(13 < ratio < 19 for ratio in ratios), (errors, ratios)  # 2^4 = 16


def test_batched_core_equals_one_by_one() -> None:
    solver = BurgersSolver(CONFIG)
    states = np.stack([pulse(s) for s in range(4)])
    actions = np.random.default_rng(9).uniform(-1, 1, (4, 8))
    batched = solver.step(states, actions)
    single = np.stack([solver.step(states[i], actions[i : i + 1])[0] for i in range(4)])
    np.testing.assert_allclose(batched, single, rtol=0, atol=1e-13)


def test_env_passes_the_checker_and_seeding_reproduces() -> None:
    env = gym.make("LinguaFluid/Burgers-v0")
    check_env(env.unwrapped, skip_render_check=True)

    def episode(seed: int) -> list[np.ndarray]:
        observation, _ = env.reset(seed=seed)
        env.action_space.seed(seed)
        trace = [observation]
        for _ in range(10):
            observation, *_ = env.step(env.action_space.sample())
            trace.append(observation)
        return trace

    first, again, other = episode(7), episode(7), episode(8)
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))
    assert not np.array_equal(first[0], other[0])


def run_episode(gain: float) -> tuple[list[float], bool, int]:
    env = gym.make("LinguaFluid/Burgers-v0")
    _, info = env.reset(seed=1)
    centres = [int(idx.mean()) for idx in actuator_indices(256, 8, 0.1)]
    l2 = [info["observation_l2"]]
    steps, truncated = 0, False
    while not truncated:
        action = -gain * info["state"][centres]
        _, reward, terminated, truncated, info = env.step(action.astype(np.float32))
        assert not terminated and reward == -info["observation_l2"]
        l2.append(info["observation_l2"])
        steps += 1
    return l2, truncated, steps


def test_proportional_control_drives_the_field_down_and_zero_action_does_not() -> None:
    controlled, truncated, steps = run_episode(gain=10.0)
    free, *_ = run_episode(gain=0.0)
    assert truncated and steps == 100
    assert 0.8 < controlled[0] < 1.3
    assert controlled[-1] < 0.2
    assert min(free) > 0.5


def test_observation_is_after_the_action_and_noise_is_optional() -> None:
    env = gym.make("LinguaFluid/Burgers-v0", sensor_noise=0.1)
    observation, info = env.reset(seed=0)
    clean = info["state"][observation_indices(CONFIG)]
    assert 0 < np.max(np.abs(observation - clean)) < 1.0
    quiet = gym.make("LinguaFluid/Burgers-v0")
    _, info = quiet.reset(seed=0)
    observation, _, _, _, info = quiet.step(np.ones(8, dtype=np.float32))
    np.testing.assert_array_equal(observation, info["state"][observation_indices(CONFIG)].astype(np.float32))
    with pytest.raises(ValueError, match="sensor_noise"):
        gym.make("LinguaFluid/Burgers-v0", sensor_noise=-1.0)


def test_render_shows_the_space_time_field() -> None:
    env = gym.make("LinguaFluid/Burgers-v0", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.zeros(8, dtype=np.float32))
    image = env.render()
    assert image.dtype == np.uint8 and image.shape[1:] == (256, 3) and image.shape[0] >= 6
    assert image.std() > 10  # not a blank picture


def test_bench_agrees_with_the_controlgym_transcription(tmp_path) -> None:
    """bench/burgers.py checks our solver against controlgym's step loop (1e-10) before it times anything."""
    import subprocess
    import sys

    result = subprocess.run(
        [sys.executable, "bench/burgers.py", "--steps", "1", "--json", str(tmp_path / "b.json")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    assert "env-steps/s" in result.stdout


def test_a_blow_up_terminates_on_the_last_finite_state_and_never_pays() -> None:
    """Sustained full forcing drives the explicit nonlinear term unstable within 10 control steps."""
    env = gym.make("LinguaFluid/Burgers-v0")
    env.reset(seed=0)
    push = np.full(8, 10.0, np.float32)
    rewards, terminated, step = [], False, 0
    while not terminated:
        obs, reward, terminated, truncated, info = env.step(push)
        rewards.append(reward)
        step += 1
        assert not truncated and step < 100
    assert info["diverged"] and np.all(np.isfinite(obs)) and np.isfinite(reward)
    assert reward == pytest.approx(-info["observation_l2"] * (100 - step + 1))  # charged for every step left
    assert sum(rewards) < -info["observation_l2"] * 100 * 0.9  # worse than sitting at that state all episode
    vector = gym.make_vec("LinguaFluid/Burgers-v0", num_envs=2, vectorization_mode="vector_entry_point")
    vector.reset(seed=[0, 0])
    for _ in range(step):
        _, rewards_now, terminated_now, _, infos = vector.step(np.stack([push, push]))
    assert terminated_now.all() and infos["diverged"].all()  # the batched solver agrees
    assert rewards_now.tolist() == [reward, reward]
