"""Actions in [-1, 1]: with `env.rescale_actions` the policy acts in [-1, 1]^n and the envs keep their physical
units, so PPO's initial Gaussian (mean 0, std 1) explores the whole action box instead of a tenth of Burgers'
[-10, 10]. Training (`UnitActionVecEnv`) and evaluation (`UnitActionWrapper`) apply the same affine map
(`unit_to_box`)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper


def unit_box(space: gym.spaces.Box) -> gym.spaces.Box:
    return gym.spaces.Box(-1.0, 1.0, shape=space.shape, dtype=np.float32)


def unit_to_box(action: np.ndarray, space: gym.spaces.Box) -> np.ndarray:
    """[-1, 1] -> [low, high], affinely; out-of-range inputs are clipped first."""
    unit = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
    return (space.low + (unit + 1.0) * 0.5 * (space.high - space.low)).astype(space.dtype)


def box_to_unit(action: np.ndarray, space: gym.spaces.Box) -> np.ndarray:
    """[low, high] -> [-1, 1], the inverse of `unit_to_box` (an action in the env's units as the policy gives it)."""
    box = np.clip(np.asarray(action, dtype=np.float64), space.low, space.high)
    return (2.0 * (box - space.low) / (space.high - space.low) - 1.0).astype(np.float32)


def action_box(space: gym.spaces.Space[Any]) -> gym.spaces.Box:
    if not isinstance(space, gym.spaces.Box):
        raise TypeError(f"actions in [-1, 1] stand for a Box of actions, not a {type(space).__name__}")
    return space


class UnitActionVecEnv(VecEnvWrapper):
    """Presents the action box as [-1, 1]^n and maps each action back to the env's own box."""

    def __init__(self, venv: VecEnv) -> None:
        self.env_space = action_box(venv.action_space)
        super().__init__(venv, action_space=unit_box(self.env_space))

    def step_async(self, actions: np.ndarray) -> None:
        self.venv.step_async(unit_to_box(actions, self.env_space))

    def reset(self) -> Any:
        return self.venv.reset()

    def step_wait(self) -> Any:
        return self.venv.step_wait()


def env_actions(venv: VecEnv, actions: np.ndarray) -> np.ndarray:
    """`actions` given to `venv` as its envs receive them: mapped by each `UnitActionVecEnv` below it."""
    while isinstance(venv, VecEnvWrapper):
        if isinstance(venv, UnitActionVecEnv):
            actions = unit_to_box(actions, venv.env_space)
        venv = venv.venv
    return actions


class UnitActionWrapper(gym.ActionWrapper):
    """The single-env form of `UnitActionVecEnv`, for evaluation rollouts."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.env_space = action_box(env.action_space)
        self.action_space = unit_box(self.env_space)

    def action(self, action: np.ndarray) -> np.ndarray:
        return unit_to_box(action, self.env_space)
