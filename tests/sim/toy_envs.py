"""Toy envs registered the ways Gymnasium allows and users do (`--import tests.sim.toy_envs`): a class as the
entry point, a function as the entry point, and a `reset` that takes no `options`. None of them renders."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces


class DriftEnv(gym.Env):
    """x drifts by the action; the reward is -x^2; 20 steps an episode."""

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012

    def __init__(self, gain: float = 1.0) -> None:
        self.gain = gain
        self.action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (1,), np.float32)
        self.x = 0.0

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.x = float(self.np_random.uniform(-1, 1))
        return np.array([self.x], np.float32), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        self.x += self.gain * float(np.clip(action[0], -1, 1)) * 0.1
        return np.array([self.x], np.float32), -(self.x**2), False, False, {"distance": abs(self.x)}


class NoOptionsDriftEnv(DriftEnv):
    """controlgym 1.0's way: `reset(seed=None)` only."""

    def reset(self, seed: int | None = None) -> tuple[np.ndarray, dict]:  # type: ignore[override]
        return super().reset(seed=seed)


def make_drift(gain: float = 1.0) -> gym.Env:
    return DriftEnv(gain)


for env_id, entry_point in (
    ("Toy/ClassEntry-v0", DriftEnv),
    ("Toy/FunctionEntry-v0", make_drift),
    ("Toy/NoOptions-v0", NoOptionsDriftEnv),
):
    if env_id not in gym.registry:
        gym.register(env_id, entry_point=entry_point, max_episode_steps=20)
