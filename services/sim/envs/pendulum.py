"""Gymnasium's Pendulum-v1, N envs in one numpy step: the pendulum task's vector env from 2 envs up.

Stepped one after another (`SequentialVectorEnv`), 16 single pendulums take about 180 us a step here, most of what
a 16-env worker spends on a request; this steps them all at once, in 54 us (`EnvBatch.step`, hot). Numpy's fixed
cost per call makes it slower than the single env for 1 env (23 us against 17), so `pendulum_vector_env` keeps
SequentialVectorEnv there.

It is equal, bit for bit, to Gymnasium's SyncVectorEnv over `gym.make("Pendulum-v1")` seeded alike, autoresets
included (tests/sim/test_vector_envs.py): the same operations on the same dtypes, element by element. The one
exception is the cost's squares: on a numpy scalar `x ** 2` is libm's pow, which differs from an array's `x * x` in
the last bit for about 1 value in 1,000, so the cost is the single env's own scalar expression, env by env. The
constants and spaces are read from Gymnasium's own PendulumEnv, so there is one source of them.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.envs.classic_control.pendulum import DEFAULT_X, DEFAULT_Y, PendulumEnv, angle_normalize
from gymnasium.vector import AutoresetMode
from linguafluid.sim.envs.vector import BatchedVectorEnv, EnvGenerators, EnvView, SequentialVectorEnv, Step

ENV_ID = "Pendulum-v1"


def pendulum_vector_env(
    num_envs: int, *, autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP, **make_kwargs: Any
) -> gym.vector.VectorEnv:
    """The pendulum task's vector env: Gymnasium's single env for 1 env, the batched one from 2 (the faster each)."""
    if num_envs == 1:
        return SequentialVectorEnv([lambda: gym.make(ENV_ID, **make_kwargs)], autoreset_mode=autoreset_mode)
    return PendulumVectorEnv(num_envs, autoreset_mode=autoreset_mode, **make_kwargs)


class PendulumView(EnvView):
    """One pendulum of the batch, as the dashboard's picture reads a single env (`unwrapped.state`)."""

    vector_env: PendulumVectorEnv

    @property
    def state(self) -> np.ndarray:
        return self.vector_env.state[self.env]


class PendulumVectorEnv(BatchedVectorEnv):
    def __init__(
        self,
        num_envs: int = 1,
        *,
        g: float = 10.0,
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
    ) -> None:
        single = PendulumEnv(g=g)
        super().__init__(num_envs, single.observation_space, single.action_space, autoreset_mode)
        self.g, self.m, self.l, self.dt = single.g, single.m, single.l, single.dt
        self.max_speed, self.max_torque = single.max_speed, single.max_torque
        self.max_episode_steps = max_episode_steps or int(gym.spec(ENV_ID).max_episode_steps or 200)
        self.state = np.zeros((num_envs, 2))  # theta, theta_dot per env (float64, as the single env keeps them)
        self.elapsed = np.zeros(num_envs, dtype=np.int64)  # steps into the episode (the TimeLimit's count)
        self.generators = EnvGenerators(num_envs)

    def env_view(self, env: int) -> PendulumView:
        return PendulumView(self, env)

    def reset_env(self, env: int, seed: int | None, options: dict[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        high = np.array([float(options.get("x_init", DEFAULT_X)), float(options.get("y_init", DEFAULT_Y))])
        self.state[env] = self.generators.for_episode(env, seed).uniform(low=-high, high=high)
        self.elapsed[env] = 0
        return self._observations_of(np.array([env]))[0], {}

    def step_envs(self, actions: np.ndarray, stepping: np.ndarray) -> dict[int, Step]:
        envs = np.flatnonzero(stepping)
        rows = slice(None) if len(envs) == self.num_envs else envs  # a view, not a copy, when all step (usual)
        th, thdot = self.state[rows, 0], self.state[rows, 1]
        # np.minimum/np.maximum are np.clip's result at a fraction of its call cost, NaN included
        u = np.minimum(np.maximum(actions[rows, 0], -self.max_torque), self.max_torque)
        costs = [_cost(*args) for args in zip(th, thdot, u, strict=True)]  # numpy scalars, as the single env's
        g, m, l, dt = self.g, self.m, self.l, self.dt  # noqa: E741  (the single env's names)
        new_thdot = thdot + (3 * g / (2 * l) * np.sin(th) + 3.0 / (m * l**2) * u) * dt
        new_thdot = np.minimum(np.maximum(new_thdot, -self.max_speed), self.max_speed)
        self.state[rows, 0] = th + new_thdot * dt
        self.state[rows, 1] = new_thdot
        self.elapsed[rows] += 1
        observations = self._observations_of(rows)
        truncated = (self.elapsed[rows] >= self.max_episode_steps).tolist()
        return {int(env): (observations[row], -costs[row], False, truncated[row], {}) for row, env in enumerate(envs)}

    def _observations_of(self, rows: slice | np.ndarray) -> np.ndarray:
        th, thdot = self.state[rows, 0], self.state[rows, 1]
        observations = np.empty((len(th), 3), dtype=np.float32)  # each float64 column rounds to float32 on assignment
        observations[:, 0], observations[:, 1], observations[:, 2] = np.cos(th), np.sin(th), thdot
        return observations


def _cost(th: np.float64, thdot: np.float64, u: np.float32) -> float:
    """PendulumEnv.step's cost, on one env's numpy scalars (the same operations, so the same bits)."""
    return float(angle_normalize(th) ** 2 + 0.1 * thdot**2 + 0.001 * (u**2))
