"""The vector envs a run trains on: in-process (`--local`) or the task's remote Zenoh workers."""

from __future__ import annotations

import gymnasium as gym
import linguafluid.sim.envs  # noqa: F401  (registers LinguaFluid ids)
from linguafluid.sim.remote import RemoteVecEnv
from linguafluid.trainer.config import TaskConfig
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecMonitor


def make_vec_env(
    config: TaskConfig,
    *,
    local: bool,
    n_envs: int | None = None,
    connect: list[str] | None = None,
    min_workers: int = 1,
    discovery_timeout: float = 60.0,
) -> VecEnv:
    """VecMonitor on top, so episode statistics are those of the env's own (physical) reward."""
    if local:
        count = n_envs or config.env.n_envs
        venv: VecEnv = DummyVecEnv([lambda: gym.make(config.env.id, **config.env.kwargs) for _ in range(count)])
    else:
        venv = RemoteVecEnv(config.task, connect=connect, min_workers=min_workers, discovery_timeout=discovery_timeout)
    return VecMonitor(venv)
