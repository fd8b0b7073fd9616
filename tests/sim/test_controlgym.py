"""controlgym's PDE suite by id (`controlgym/<Name>-v0`): Gymnasium's contract, and controlgym's own states to the
bit. Over a worker, a controlgym id equals in-process (tests/sim/test_generic_envs.py)."""

from __future__ import annotations

import warnings

import gymnasium as gym
import linguafluid  # noqa: F401  (registers the ids)
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from linguafluid.sim.envs.controlgym_pde import DEFAULT_SIZES, PDE_ENVS, env_ids, import_controlgym

controlgym = import_controlgym()
NAMES = sorted(PDE_ENVS)


def test_importing_controlgym_leaves_the_warning_filters_as_they_were() -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        gym.make("controlgym/Wave-v0")  # the first make imports controlgym in a fresh process; here: again
        warnings.warn("a warning stays a warning", UserWarning, stacklevel=1)
    assert [str(w.message) for w in caught][-1] == "a warning stays a warning"
    assert not any(action == "error" and category is Warning for action, _, category, *_ in warnings.filters)


def test_every_pde_env_of_controlgym_is_registered() -> None:
    import inspect

    import controlgym.envs.registrations as registrations

    source = inspect.getsource(registrations.make)
    assert all(f'"{pde_id}"' in source for pde_id in PDE_ENVS.values())  # controlgym's own list of PDE ids
    assert set(env_ids()) <= set(gym.registry)
    assert len(env_ids()) == 10


@pytest.mark.parametrize("name", NAMES)
def test_each_id_passes_gymnasiums_env_checker(name: str) -> None:
    env = gym.make(f"controlgym/{name}-v0", n_steps=5)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.dtype == np.float32 and env.action_space.dtype == np.float32
    assert np.all(np.isfinite(env.action_space.low)) and np.all(np.isfinite(env.action_space.high))


@pytest.mark.parametrize("name", NAMES)
def test_each_ids_states_are_controlgyms_own_bit_for_bit(name: str) -> None:
    """The same seed and actions through our id and through controlgym's class, stepped directly: the same states,
    the same rewards, every step (controlgym draws from the generator Gymnasium seeds)."""
    steps = 12
    ours = gym.make(f"controlgym/{name}-v0", n_steps=steps).unwrapped
    theirs = controlgym.make(PDE_ENVS[name], n_steps=steps, action_limit=1.0, **DEFAULT_SIZES[name])
    ours.reset(seed=5)
    theirs.reset(seed=5)
    np.testing.assert_array_equal(ours.state, theirs.state)
    actions = np.random.default_rng(1).uniform(-1, 1, (steps, ours.action_space.shape[0]))
    for action in actions:
        _, reward, terminated, truncated, info = ours.step(action.astype(np.float32))
        _, their_reward, *_ = theirs.step(action.astype(np.float32).astype(np.float64))
        np.testing.assert_array_equal(ours.state, theirs.state)
        assert reward == their_reward
        assert info["energy"] == pytest.approx(np.mean((theirs.state - theirs.target_state) ** 2), rel=1e-12)
    assert truncated and not terminated  # the time limit is truncation, not termination


def test_process_noise_comes_from_the_same_stream_as_controlgyms() -> None:
    ours = gym.make("controlgym/Burgers-v0", process_noise_cov=0.01).unwrapped
    theirs = controlgym.make("burgers", process_noise_cov=0.01, action_limit=1.0, **DEFAULT_SIZES["Burgers"])
    ours.reset(seed=9)
    theirs.reset(seed=9)
    for _ in range(5):
        ours.step(np.zeros(8, dtype=np.float32))
        theirs.step(np.zeros(8))
    np.testing.assert_array_equal(ours.state, theirs.state)
    assert ours.state.std() > 0


def test_the_observation_is_of_the_state_after_the_step_and_the_info_has_energy_and_effort() -> None:
    env = gym.make("controlgym/Fisher-v0", sensor_noise_cov=0.0).unwrapped
    observation, info = env.reset(seed=0)
    np.testing.assert_array_equal(observation, (env.pde.C @ env.state).astype(np.float32))
    action = np.full(8, 0.5, dtype=np.float32)
    observation, _, _, _, info = env.step(action)
    np.testing.assert_array_equal(observation, (env.pde.C @ env.state).astype(np.float32))
    assert info["effort"] == pytest.approx(0.25)
    assert info["energy"] == pytest.approx(np.mean(env.state**2))


def test_sensor_noise_is_seeded_and_leaves_controlgyms_stream_alone() -> None:
    first, second = (gym.make("controlgym/Wave-v0").unwrapped for _ in range(2))
    a, _ = first.reset(seed=3)
    b, _ = second.reset(seed=3)
    np.testing.assert_array_equal(a, b)
    c, _ = second.reset(seed=4)
    assert not np.array_equal(a, c)
    clean = (first.pde.C @ first.state).astype(np.float32)
    assert 0.2 < np.std(a - clean) < 0.8  # controlgym's default sensor noise: variance 0.25


def test_actions_are_clipped_to_the_bounded_box() -> None:
    big, clipped = (gym.make("controlgym/ConvectionDiffusionReaction-v0").unwrapped for _ in range(2))
    big.reset(seed=0)
    clipped.reset(seed=0)
    _, _, _, _, info = big.step(np.full(8, 50.0, dtype=np.float32))
    clipped.step(np.ones(8, dtype=np.float32))
    np.testing.assert_array_equal(big.state, clipped.state)
    assert info["effort"] == 1.0


def test_a_blow_up_is_termination_with_finite_numbers() -> None:
    env = gym.make("controlgym/KuramotoSivashinsky-v0", integration_time=0.5, action_limit=100.0).unwrapped
    env.reset(seed=0)
    for _ in range(200):
        observation, reward, terminated, truncated, _ = env.step(np.full(8, 100.0, dtype=np.float32))
        assert np.all(np.isfinite(observation)) and np.isfinite(np.float32(reward))
        if terminated:
            break
    assert terminated and not truncated


def test_reset_takes_a_state_in_options() -> None:
    env = gym.make("controlgym/Schrodinger-v0").unwrapped
    start = np.linspace(-1, 1, env.pde.n_state)
    env.reset(seed=0, options={"state": start})
    np.testing.assert_array_equal(env.state, start)


def test_controlgyms_own_sizes_are_one_make_argument_away() -> None:
    env = gym.make("controlgym/KuramotoSivashinsky-v0", n_state=256, integration_time=0.005).unwrapped
    assert env.pde.n_state == 256 and env.state.shape == (256,)
