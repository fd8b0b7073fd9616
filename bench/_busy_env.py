"""`Bench/Busy-v0`: an env whose step busy-waits `step_ms` and touches nothing, with a controlgym id's spaces (8
actions, 10 observations): what serving any step of that length costs on a worker, whatever the physics."""

from __future__ import annotations

import time
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces


class BusyEnv(gym.Env):
    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012  (Gymnasium's own attribute)

    def __init__(self, step_ms: float = 0.0) -> None:
        self.step_s = step_ms / 1e3
        self.action_space = spaces.Box(-1.0, 1.0, (8,), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (10,), np.float32)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        return np.zeros(10, np.float32), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        end = time.perf_counter() + self.step_s
        while time.perf_counter() < end:
            pass
        return np.zeros(10, np.float32), 0.0, False, False, {"energy": 0.0, "effort": 0.0}


if "Bench/Busy-v0" not in gym.registry:
    gym.register("Bench/Busy-v0", entry_point=BusyEnv, max_episode_steps=10**9)
