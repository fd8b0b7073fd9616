"""The batched simulators as Gymnasium vector envs: `gym.make_vec(id, vectorization_mode="vector_entry_point")`
gives, bit for bit, what Gymnasium's own SyncVectorEnv gives over as many single envs seeded alike, autoresets
included, in both of Gymnasium's autoreset modes."""

from __future__ import annotations

import gymnasium as gym
import linguafluid  # noqa: F401  (importing it registers the ids)
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode
from linguafluid.sim.envs.burgers import BurgersVectorEnv
from linguafluid.sim.envs.cylinder import CylinderWakeVectorEnv
from linguafluid.sim.envs.pendulum import PendulumVectorEnv, pendulum_vector_env
from linguafluid.sim.envs.vector import SequentialVectorEnv
from linguafluid.sim.tasks import ENV_IDS, get_task


def _assert_same_infos(ours: dict, theirs: dict) -> None:
    assert set(ours) == set(theirs)
    for key, value in theirs.items():
        if isinstance(value, dict):
            _assert_same_infos(ours[key], value)
        elif isinstance(value, np.ndarray) and value.dtype == object:  # final_obs, final_info: one entry per env
            assert len(ours[key]) == len(value)
            for mine, theirs_entry in zip(ours[key], value, strict=True):
                if isinstance(theirs_entry, dict):
                    _assert_same_infos(mine, theirs_entry)
                else:
                    np.testing.assert_array_equal(mine, theirs_entry, err_msg=key)
        else:
            np.testing.assert_array_equal(np.asarray(ours[key]), np.asarray(value), err_msg=key)


def _compare(env_id: str, num_envs: int, steps: int, mode: AutoresetMode, actions_of, ours=None) -> None:
    if ours is None:
        ours = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", autoreset_mode=mode)
    reference = gym.make_vec(
        env_id, num_envs=num_envs, vectorization_mode="sync", vector_kwargs={"autoreset_mode": mode}
    )
    assert ours.metadata["autoreset_mode"] is mode
    assert ours.single_action_space == reference.single_action_space
    assert ours.observation_space == reference.observation_space
    obs, infos = ours.reset(seed=7)
    ref_obs, ref_infos = reference.reset(seed=7)
    np.testing.assert_array_equal(obs, ref_obs)
    _assert_same_infos(infos, ref_infos)
    ended = 0
    for step in range(steps):
        actions = actions_of(step, ours.action_space)
        result, ref = ours.step(actions), reference.step(actions)
        for a, b in zip(result[:4], ref[:4], strict=True):
            np.testing.assert_array_equal(a, b)
        _assert_same_infos(result[4], ref[4])
        ended += int(np.sum(result[2] | result[3]))
    assert ended >= num_envs  # the run crossed an autoreset in every env
    ours.close()
    reference.close()


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_burgers_vector_env_equals_sync_vector_env(mode: AutoresetMode) -> None:
    rng = np.random.default_rng(0)

    def actions(step: int, space: gym.spaces.Box) -> np.ndarray:
        return rng.uniform(-12.0, 12.0, space.shape).astype(np.float32)  # some outside the box: clipped alike

    _compare("LinguaFluid/Burgers-v0", 3, 103, mode, actions)


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_cylinder_vector_env_equals_sync_vector_env(mode: AutoresetMode) -> None:
    def actions(step: int, space: gym.spaces.Box) -> np.ndarray:
        return np.array([[-4.0], [6.0]], dtype=np.float32) if step % 3 else np.array([[2.0], [0.0]], np.float32)

    _compare("LinguaFluid/CylinderWake-v0", 2, 32, mode, actions)


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_sequential_vector_env_equals_sync_vector_env(mode: AutoresetMode) -> None:
    """The pendulum's vector env (no batched solver): single envs one after another, as SyncVectorEnv steps them."""
    rng = np.random.default_rng(2)

    def actions(step: int, space: gym.spaces.Box) -> np.ndarray:
        return rng.uniform(-3.0, 3.0, space.shape).astype(np.float32)

    ours = SequentialVectorEnv([lambda: gym.make("Pendulum-v1") for _ in range(3)], autoreset_mode=mode)
    _compare("Pendulum-v1", 3, 205, mode, actions, ours=ours)


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_pendulum_vector_env_equals_sync_vector_env(mode: AutoresetMode) -> None:
    """Gymnasium's pendulum in one numpy step: torques beyond the bound, speeds at the clip, 205 steps (an
    autoreset at 200 in every env)."""
    rng = np.random.default_rng(3)

    def actions(step: int, space: gym.spaces.Box) -> np.ndarray:
        return rng.uniform(-3.0, 3.0, space.shape).astype(np.float32)

    _compare("Pendulum-v1", 4, 205, mode, actions, ours=PendulumVectorEnv(4, autoreset_mode=mode))


def test_pendulum_vector_env_takes_reset_options_and_gravity_as_the_single_env_does() -> None:
    ours = PendulumVectorEnv(2, g=9.81)
    reference = gym.make_vec("Pendulum-v1", num_envs=2, vectorization_mode="sync", g=9.81)
    options = {"x_init": 0.5, "y_init": 0.25}
    np.testing.assert_array_equal(ours.reset(seed=5, options=options)[0], reference.reset(seed=5, options=options)[0])
    assert np.abs(ours.state[:, 0]).max() <= 0.5 and np.abs(ours.state[:, 1]).max() <= 0.25
    step = np.array([[1.5], [-0.5]], dtype=np.float32)
    for a, b in zip(ours.step(step)[:4], reference.step(step)[:4], strict=True):
        np.testing.assert_array_equal(a, b)


def test_the_pendulum_task_steps_one_env_alone_and_several_batched() -> None:
    task = get_task("pendulum")
    assert isinstance(task.make_vec(1).unwrapped, SequentialVectorEnv)
    assert isinstance(task.make_vec(4).unwrapped, PendulumVectorEnv)
    assert task.make_vec(2, g=9.81).unwrapped.g == 9.81 == pendulum_vector_env(1, g=9.81).envs[0].unwrapped.g


def test_every_id_registers_its_vector_env_and_episode_length() -> None:
    for env_id, entry in ENV_IDS.items():
        spec = gym.spec(env_id)
        assert spec.vector_entry_point == entry.vector_entry_point and spec.max_episode_steps == entry.max_episode_steps
        single = gym.make(env_id).unwrapped
        assert single.max_steps == spec.max_episode_steps  # the env's own truncation agrees with the registration


def test_vector_envs_refuse_bad_arguments() -> None:
    with pytest.raises(ValueError, match="num_envs"):
        BurgersVectorEnv(0)
    with pytest.raises(ValueError, match="autoreset_mode"):
        BurgersVectorEnv(2, autoreset_mode=AutoresetMode.DISABLED)
    with pytest.raises(ValueError, match="differs from control_steps"):
        CylinderWakeVectorEnv(2, max_episode_steps=40)
    env = BurgersVectorEnv(2)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros((3, 8)))
    with pytest.raises(ValueError, match="seeds"):
        env.reset(seed=[1, 2, 3])
