"""`LinguaFluid/Burgers-v0`: steer a 1D viscous Burgers field to zero with 8 rectangular actuators."""

from __future__ import annotations

from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from linguafluid.sim.physics.burgers import (
    BurgersConfig,
    BurgersSolver,
    field_l2,
    initial_condition,
    observation_l2,
    observe,
)
from linguafluid.sim.render import colormap_image


class BurgersEnv(gym.Env[np.ndarray, np.ndarray]):
    """The paper's Burgers task (controlgym's Burgers env at its defaults, on our own solver).

    - State: u on 256 periodic grid points, nu = 0.001; initial sech pulse of random height and width.
    - Action: 8 actuator amplitudes in [-action_bound, action_bound], held over a 0.05 control interval.
    - Observation: u at 10 sensors (grid indices 0, 25, ..., 225), plus optional Gaussian sensor noise. It is the
      observation of the state *after* the action; controlgym returns the pre-action one.
    - Reward (physical): -||observation||_2. Episodes are truncated after 100 steps; they terminate only if the
      solver diverges (`info["diverged"]`; see `_diverged`).
    - info: `state` (the full field), `observation_l2`, `field_l2` (root-mean-square of the field), `time`.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        *,
        max_steps: int = 100,
        sensor_noise: float = 0.0,
        action_bound: float = 10.0,
        config: BurgersConfig | None = None,
        render_mode: str | None = None,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        if sensor_noise < 0:
            raise ValueError("sensor_noise must be >= 0")
        self.config = config or BurgersConfig()
        self.solver = BurgersSolver(self.config)
        self.max_steps = max_steps
        self.sensor_noise = sensor_noise
        self.render_mode = render_mode
        self.action_space = spaces.Box(-action_bound, action_bound, (self.config.n_actuators,), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.config.n_observations,), np.float32)
        self._u = np.zeros(self.config.n_state)
        self._steps = 0
        self._history: list[np.ndarray] = []

    def _observation(self) -> np.ndarray:
        clean = observe(self._u, self.config)[0]
        if self.sensor_noise:
            clean = clean + self.np_random.normal(0.0, self.sensor_noise, clean.shape)
        return clean.astype(np.float32)

    def _info(self, observation: np.ndarray) -> dict[str, Any]:
        return {
            "state": self._u.copy(),
            "observation_l2": float(observation_l2(observation)[0]),
            "field_l2": float(field_l2(self._u)[0]),
            "time": self._steps * self.config.control_dt,
        }

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):  # type: ignore[override]
        super().reset(seed=seed)
        self._u = initial_condition(self.config, self.np_random)
        self._steps = 0
        self._history = [self._u.copy()]
        observation = self._observation()
        return observation, self._info(observation)

    def _clip(self, action: np.ndarray) -> np.ndarray:
        return np.clip(np.asarray(action, dtype=np.float64), self.action_space.low, self.action_space.high)

    def step(self, action: np.ndarray):  # type: ignore[override]
        with np.errstate(over="ignore", invalid="ignore"):  # a blow-up is detected and handled in _finish_step
            advanced = self.solver.step(self._u, self._clip(action)[None, :])[0]
        return self._finish_step(advanced)

    @staticmethod
    def step_many(envs: list[BurgersEnv], actions: np.ndarray) -> list[tuple]:
        """Step several envs with one batched solver call; the same results as `env.step` on each."""
        states = np.stack([env._u for env in envs])
        clipped = np.stack([env._clip(action) for env, action in zip(envs, actions, strict=True)])
        with np.errstate(over="ignore", invalid="ignore"):
            advanced = envs[0].solver.step(states, clipped)
        return [env._finish_step(u) for env, u in zip(envs, advanced, strict=True)]

    def _finish_step(self, u: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        self._steps += 1
        if not np.all(np.isfinite(u)):
            return self._diverged()
        self._u = u
        self._history.append(self._u.copy())
        observation = self._observation()
        info = self._info(observation)
        reward = -info["observation_l2"]
        return observation, reward, False, self._steps >= self.max_steps, info

    def _diverged(self) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """The solver blew up (sustained same-sign forcing near the bounds drives |u| past the explicit nonlinear
        term's stability limit, about |u| = 4 at the internal step 0.001). The episode terminates on the last
        finite state, which counts as absorbing: its cost is charged for every step the episode had left, so
        diverging never pays."""
        observation = self._observation()
        info = {**self._info(observation), "diverged": True}
        remaining = self.max_steps - self._steps + 1
        return observation, -info["observation_l2"] * remaining, True, False, info

    def render(self) -> np.ndarray | None:  # type: ignore[override]
        return self.image() if self.render_mode == "rgb_array" else None

    def image(self) -> np.ndarray:
        """Space-time image of the field so far: time runs down, space across (blue negative, red positive)."""
        field = np.array(self._history)
        scale = max(float(np.abs(field).max()), 1e-12)
        return colormap_image(field, -scale, scale, "RdBu_r")
