"""N envs of one task stepped together, with SB3 VecEnv auto-reset semantics (as DummyVecEnv does it)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np


@dataclass
class BatchStep:
    observations: np.ndarray
    rewards: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray
    terminal_observations: np.ndarray  # rows meaningful where an episode ended
    infos: list[dict[str, Any]]


class EnvBatch:
    """Steps all envs in one call. Env classes may offer `step_many(envs, actions)` to advance them in one solver
    call (the Burgers core is batched); the results are the same as stepping one by one."""

    def __init__(self, envs: list[gym.Env]) -> None:
        if not envs:
            raise ValueError("an EnvBatch needs at least one env")
        self.envs = envs
        self.observation_space = envs[0].observation_space
        self.action_space = envs[0].action_space
        self._step_many = getattr(type(envs[0].unwrapped), "step_many", None)

    def __len__(self) -> int:
        return len(self.envs)

    def reset(self, seeds: list[int] | None = None) -> tuple[np.ndarray, list[dict[str, Any]]]:
        results = [env.reset(seed=None if seeds is None else seeds[i]) for i, env in enumerate(self.envs)]
        return np.stack([obs for obs, _ in results]), [info for _, info in results]

    def step(self, actions: np.ndarray) -> BatchStep:
        if self._step_many is not None and all(env is env.unwrapped for env in self.envs):  # no wrappers to honour
            outcomes = self._step_many(self.envs, actions)
        else:
            outcomes = [env.step(action) for env, action in zip(self.envs, actions, strict=True)]
        observations, rewards, terminated, truncated, infos = (list(column) for column in zip(*outcomes, strict=True))
        terminal = np.stack(observations)
        for i, env in enumerate(self.envs):
            if terminated[i] or truncated[i]:
                observations[i], _ = env.reset()
        return BatchStep(
            observations=np.stack(observations),
            rewards=np.asarray(rewards, dtype=np.float64),
            terminated=np.asarray(terminated, dtype=bool),
            truncated=np.asarray(truncated, dtype=bool),
            terminal_observations=terminal,
            infos=infos,
        )

    def close(self) -> None:
        for env in self.envs:
            env.close()
