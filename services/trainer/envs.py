"""The envs a run trains and evaluates on: in-process (`--local`) or the task's remote Zenoh workers, with actions
in [-1, 1] where the config rescales them (`linguafluid.trainer.vecenvs`)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
from linguafluid.sim.batch import EnvBatch
from linguafluid.trainer.config import TaskConfig
from linguafluid.trainer.vecenvs.in_process import LocalVecEnv
from linguafluid.trainer.vecenvs.remote import RemoteVecEnv
from linguafluid.trainer.vecenvs.unit_actions import UnitActionVecEnv, UnitActionWrapper
from stable_baselines3.common.vec_env import VecEnv, VecMonitor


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
    stack_workers: list[str] | None = None,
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
            workers=config.env.workers or stack_workers or None,
        )
    if config.env.rescale_actions:
        venv = UnitActionVecEnv(venv)
    return VecMonitor(venv)
