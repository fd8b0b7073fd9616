"""The vector envs a run trains on: in-process (`--local`) or the task's remote Zenoh workers.

With `env.rescale_actions` the policy acts in [-1, 1]^n and the envs keep their physical units: PPO's initial
Gaussian (mean 0, std 1) then explores the whole action box instead of a tenth of Burgers' [-10, 10]. Training and
evaluation apply the same affine map (`unit_to_box`).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from linguafluid.settings import TrainerSettings
from linguafluid.sim.batch import EnvBatch
from linguafluid.trainer.config import TaskConfig
from linguafluid.trainer.in_process import LocalVecEnv
from linguafluid.trainer.remote import RemoteVecEnv
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper, VecMonitor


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


def make_env(config: TaskConfig, **overrides: Any) -> gym.Env:
    """One in-process env as the policy sees it (make arguments from the config, then `overrides`)."""
    env = config.sim_task.make(env_id=config.env.id, **{**config.env.kwargs, **overrides})
    return UnitActionWrapper(env) if config.env.rescale_actions else env


def make_vec_env(
    config: TaskConfig,
    *,
    local: bool,
    n_envs: int | None = None,
    connect: list[str] | None = None,
    min_workers: int = 1,
    discovery_timeout: float = 60.0,
) -> VecEnv:
    """The task's envs (`SimTask.make_vec`: in-process, or served by its Zenoh workers), VecMonitor on top, so
    episode statistics are those of the env's own (physical) reward."""
    if local:
        task = config.sim_task
        vector_env = task.make_vec(n_envs or config.env.n_envs, env_id=config.env.id, **config.env.kwargs)
        venv: VecEnv = LocalVecEnv(EnvBatch(vector_env))
    else:
        venv = RemoteVecEnv(
            config.task,
            connect=connect,
            min_workers=min_workers,
            discovery_timeout=discovery_timeout,
            make_kwargs=config.env.kwargs,
            env_id=config.env.id,
            workers=config.env.workers or TrainerSettings().workers_of(config.task) or None,
        )
    if config.env.rescale_actions:
        venv = UnitActionVecEnv(venv)
    return VecMonitor(venv)
