"""PPO's rollout with the next step in flight during this step's bookkeeping.

SB3's `collect_rollouts` does nothing between `step_async` and `step_wait`: each step's round trip to the workers
waits on its own. Here, as soon as step t's observations arrive, the policy picks step t+1's actions and they are
sent; step t's bookkeeping (episode statistics, the callback, the time-limit bootstrap, the buffer) then runs while
the workers compute step t+1.

The rollout buffer is bit-identical to SB3's for the same seed (tests/trainer/test_overlap.py): the policy's random
draws happen in the same order, since what moves ahead of them (the value of a terminal observation, the buffer)
draws none. A callback whose `on_step` draws torch random numbers would see them in another order; LinguaFluid's
do not. The last step of a rollout is not sent ahead: the policy changes before the next rollout's first step.

The rollout's own policy calls run in torch's inference mode and without torch.distributions' argument checks:
about a quarter of a step's policy call on a 64x64 MLP (313 against 235 us, one process, hot), with the same
numbers. The update that follows still checks its distributions, so a NaN from the network still raises there.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, NamedTuple

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm
from stable_baselines3.common.utils import obs_as_tensor
from stable_baselines3.common.vec_env import VecEnv


class _Chosen(NamedTuple):
    actions: np.ndarray
    values: th.Tensor
    log_probs: th.Tensor
    clipped_actions: np.ndarray


@contextmanager
def _unchecked_distributions() -> Iterator[None]:
    checked = th.distributions.Distribution._validate_args
    th.distributions.Distribution.set_default_validate_args(False)
    try:
        yield
    finally:
        th.distributions.Distribution.set_default_validate_args(checked)


def _choose(model: OnPolicyAlgorithm, observations: Any, n_steps: int, num_envs: int) -> _Chosen:
    """The policy's step for `observations`, exactly as SB3's rollout takes it (noise, clipping, unscaling)."""
    if model.use_sde and model.sde_sample_freq > 0 and n_steps % model.sde_sample_freq == 0:
        model.policy.reset_noise(num_envs)
    with th.inference_mode(), _unchecked_distributions():
        actions, values, log_probs = model.policy(obs_as_tensor(observations, model.device))
    actions = actions.cpu().numpy()
    clipped_actions = actions
    if isinstance(model.action_space, spaces.Box):
        if model.policy.squash_output:
            clipped_actions = model.policy.unscale_action(clipped_actions)
        else:
            clipped_actions = np.clip(actions, model.action_space.low, model.action_space.high)
    return _Chosen(actions, values, log_probs, clipped_actions)


def collect_rollouts_overlapped(
    model: OnPolicyAlgorithm, env: VecEnv, callback: BaseCallback, rollout_buffer: RolloutBuffer, n_rollout_steps: int
) -> bool:
    """`OnPolicyAlgorithm.collect_rollouts`, with step t+1 sent before step t's bookkeeping."""
    assert model._last_obs is not None, "No previous observation was provided"
    model.policy.set_training_mode(False)
    n_steps = 0
    rollout_buffer.reset()
    if model.use_sde:
        model.policy.reset_noise(env.num_envs)
    callback.on_rollout_start()
    chosen = _choose(model, model._last_obs, n_steps, env.num_envs)
    env.step_async(chosen.clipped_actions)
    while n_steps < n_rollout_steps:
        actions, values, log_probs, clipped_actions = chosen
        new_obs, rewards, dones, infos = env.step_wait()
        model.num_timesteps += env.num_envs
        in_flight = n_steps + 1 < n_rollout_steps
        if in_flight:
            chosen = _choose(model, new_obs, n_steps + 1, env.num_envs)
            env.step_async(chosen.clipped_actions)
        callback.update_locals(locals())
        if not callback.on_step():
            if in_flight:
                env.step_wait()  # nothing stays in flight when training stops
            return False
        model._update_info_buffer(infos, dones)
        n_steps += 1
        if isinstance(model.action_space, spaces.Discrete):
            actions = actions.reshape(-1, 1)
        for idx, done in enumerate(dones):  # a time limit's end is bootstrapped with the value function
            if (
                done
                and infos[idx].get("terminal_observation") is not None
                and infos[idx].get("TimeLimit.truncated", False)
            ):
                terminal_obs = model.policy.obs_to_tensor(infos[idx]["terminal_observation"])[0]
                with th.no_grad():
                    terminal_value = model.policy.predict_values(terminal_obs)[0]
                rewards[idx] += model.gamma * terminal_value
        # (the three ignores are SB3's own, in the collect_rollouts this follows: a Box env's observations are arrays)
        rollout_buffer.add(model._last_obs, actions, rewards, model._last_episode_starts, values, log_probs)  # type: ignore[arg-type]
        model._last_obs = new_obs  # type: ignore[assignment]
        model._last_episode_starts = dones
    with th.no_grad():
        values = model.policy.predict_values(obs_as_tensor(new_obs, model.device))  # type: ignore[arg-type]
    rollout_buffer.compute_returns_and_advantage(last_values=values, dones=dones)
    callback.update_locals(locals())
    callback.on_rollout_end()
    return True
