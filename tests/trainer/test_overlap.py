"""The overlapped rollout (linguafluid.trainer.overlap) against SB3's own `collect_rollouts`: the same seed gives
the same rollouts bit for bit, so the same trained policy, for Box actions with time-limit bootstraps, Discrete
actions with terminations, and a real worker over Zenoh."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from linguafluid.trainer.train import TrainingPPO
from linguafluid.trainer.vecenvs.remote import RemoteVecEnv
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecMonitor

from tests.sim.workers import workers

BUFFER_FIELDS = ("observations", "actions", "rewards", "episode_starts", "values", "log_probs", "advantages")


def _trained(env: VecEnv, overlap: bool, steps: int) -> TrainingPPO:
    model = TrainingPPO("MlpPolicy", env, seed=3, n_steps=128, batch_size=64, n_epochs=2, device="cpu")
    model.overlap_steps = overlap
    model.learn(steps)
    return model


def _assert_identical(sync: TrainingPPO, overlapped: TrainingPPO) -> None:
    for field in BUFFER_FIELDS:
        np.testing.assert_array_equal(getattr(overlapped.rollout_buffer, field), getattr(sync.rollout_buffer, field))
    for (name, a), (_, b) in zip(sync.policy.state_dict().items(), overlapped.policy.state_dict().items(), strict=True):
        assert th.equal(a, b), f"policy parameter {name} differs"
    assert overlapped.num_timesteps == sync.num_timesteps
    assert [e["r"] for e in overlapped.ep_info_buffer] == [e["r"] for e in sync.ep_info_buffer]


@pytest.mark.parametrize("env_id", ["Pendulum-v1", "CartPole-v1"])
def test_overlapped_rollouts_are_sb3s_bit_for_bit(env_id: str) -> None:
    """Pendulum's 200-step episodes end by the time limit inside the run (the value bootstrap); CartPole's end by
    termination (Discrete actions reshaped)."""
    steps = 2 * 128 * 2  # two rollouts of 128 steps on 2 envs: past Pendulum's first time limit
    models = [
        _trained(VecMonitor(DummyVecEnv([lambda: gym.make(env_id)] * 2)), overlap, steps) for overlap in (False, True)
    ]
    assert models[0].ep_info_buffer, "no episode ended: the test would not see the bootstrap or the reset"
    _assert_identical(*models)


def test_overlapped_rollouts_over_zenoh_are_sb3s_bit_for_bit() -> None:
    with workers("pendulum", [("overlap", 2)]) as procs, RemoteVecEnv("pendulum", connect=[procs[0].endpoint]) as env:
        models = [_trained(VecMonitor(env), overlap, 2 * 128 * 2) for overlap in (False, True)]
    assert models[0].ep_info_buffer
    _assert_identical(*models)


def test_a_callback_that_stops_training_leaves_no_step_in_flight() -> None:
    """Stopping mid-rollout waits for the step already sent: the env can be stepped again at once."""
    from stable_baselines3.common.callbacks import StopTrainingOnMaxEpisodes

    env = DummyVecEnv([lambda: gym.make("CartPole-v1")])
    model = TrainingPPO("MlpPolicy", env, seed=0, n_steps=256, device="cpu")
    model.learn(10_000, callback=StopTrainingOnMaxEpisodes(max_episodes=1))
    assert model.num_timesteps < 256
    env.step(np.zeros(1, dtype=np.int64))  # DummyVecEnv has no pending actions left to mix up
