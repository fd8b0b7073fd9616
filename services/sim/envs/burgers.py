"""`LinguaFluid/Burgers-v0`: steer a 1D viscous Burgers field to zero with 8 rectangular actuators.

`BurgersBatch` holds the physics of n fields stepped by one solver: `BurgersEnv` is it at n = 1, and
`BurgersVectorEnv` (the id's `vector_entry_point`) steps all its envs in one solver call."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from linguafluid.sim.envs.vector import BatchedVectorEnv, EnvGenerators, Step
from linguafluid.sim.physics.burgers import (
    BurgersConfig,
    BurgersSolver,
    field_l2,
    initial_condition,
    observation_l2,
    observe,
)
from linguafluid.sim.render import colormap_image


class BurgersBatch:
    """n Burgers fields stepped by one solver: the physics and per-env bookkeeping that BurgersEnv (n = 1) and
    BurgersVectorEnv share. Each call that draws (initial conditions, sensor noise) takes that env's generator."""

    def __init__(
        self, n_envs: int, *, max_steps: int, sensor_noise: float, action_bound: float, config: BurgersConfig | None
    ) -> None:
        if sensor_noise < 0:
            raise ValueError("sensor_noise must be >= 0")
        if max_steps < 1:
            raise ValueError(f"max_steps must be at least 1, got {max_steps}")
        self.config = config or BurgersConfig()
        self.solver = BurgersSolver(self.config)
        self.max_steps = max_steps
        self.sensor_noise = sensor_noise
        self.action_space = spaces.Box(-action_bound, action_bound, (self.config.n_actuators,), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.config.n_observations,), np.float32)
        self.u = np.zeros((n_envs, self.config.n_state))
        self.steps = np.zeros(n_envs, dtype=int)
        self.histories: list[list[np.ndarray]] = [[] for _ in range(n_envs)]

    def observation(self, env: int, rng: np.random.Generator) -> np.ndarray:
        clean = observe(self.u[env], self.config)[0]
        if self.sensor_noise:
            clean = clean + rng.normal(0.0, self.sensor_noise, clean.shape)
        return clean.astype(np.float32)

    def info(self, env: int, observation: np.ndarray) -> dict[str, Any]:
        return {
            "state": self.u[env].copy(),
            "observation_l2": float(observation_l2(observation)[0]),
            "field_l2": float(field_l2(self.u[env])[0]),
            "time": int(self.steps[env]) * self.config.control_dt,
        }

    def reset(self, env: int, rng: np.random.Generator) -> tuple[np.ndarray, dict[str, Any]]:
        self.u[env] = initial_condition(self.config, rng)
        self.steps[env] = 0
        self.histories[env] = [self.u[env].copy()]
        observation = self.observation(env, rng)
        return observation, self.info(env, observation)

    def advance(self, envs: list[int], actions: np.ndarray) -> np.ndarray:
        """The fields of `envs` after one control step under their rows of `actions` (clipped to the box), in one
        solver call; nothing is stored until `finish`."""
        clipped = np.clip(np.asarray(actions, dtype=np.float64), self.action_space.low, self.action_space.high)
        with np.errstate(over="ignore", invalid="ignore"):  # a blow-up is detected and handled in finish
            return self.solver.step(self.u[envs], clipped)

    def finish(self, env: int, u: np.ndarray, rng: np.random.Generator) -> Step:
        self.steps[env] += 1
        if not np.all(np.isfinite(u)):
            return self._diverged(env, rng)
        self.u[env] = u
        self.histories[env].append(u.copy())
        observation = self.observation(env, rng)
        info = self.info(env, observation)
        return observation, -info["observation_l2"], False, bool(self.steps[env] >= self.max_steps), info

    def _diverged(self, env: int, rng: np.random.Generator) -> Step:
        """The solver blew up (sustained same-sign forcing near the bounds drives |u| past the explicit nonlinear
        term's stability limit, about |u| = 4 at the internal step 0.001). The episode terminates on the last
        finite state, which counts as absorbing: its cost is charged for every step the episode had left, so
        diverging never pays."""
        observation = self.observation(env, rng)
        info = {**self.info(env, observation), "diverged": True}
        remaining = self.max_steps - int(self.steps[env]) + 1
        return observation, -info["observation_l2"] * remaining, True, False, info

    def image(self, env: int) -> np.ndarray:
        """Space-time image of the field so far: time runs down, space across (blue negative, red positive)."""
        field = np.array(self.histories[env])
        scale = max(float(np.abs(field).max()), 1e-12)
        return colormap_image(field, -scale, scale, "RdBu_r")


class BurgersEnv(gym.Env[np.ndarray, np.ndarray]):
    """The paper's Burgers task (controlgym's Burgers env at its defaults, on our own solver).

    - State: u on 256 periodic grid points, nu = 0.001; initial sech pulse of random height and width.
    - Action: 8 actuator amplitudes in [-action_bound, action_bound], held over a 0.05 control interval.
    - Observation: u at 10 sensors (grid indices 0, 25, ..., 225), plus optional Gaussian sensor noise. It is the
      observation of the state *after* the action; controlgym returns the pre-action one.
    - Reward (physical): -||observation||_2. Episodes are truncated after 100 steps; they terminate only if the
      solver diverges (`info["diverged"]`; see `BurgersBatch._diverged`).
    - info: `state` (the full field), `observation_l2`, `field_l2` (root-mean-square of the field), `time`.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 20}  # noqa: RUF012  (Gymnasium's own attribute)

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
        self.batch = BurgersBatch(
            1, max_steps=max_steps, sensor_noise=sensor_noise, action_bound=action_bound, config=config
        )
        self.config, self.solver, self.max_steps = self.batch.config, self.batch.solver, max_steps
        self.sensor_noise = sensor_noise
        self.render_mode = render_mode
        self.action_space = self.batch.action_space
        self.observation_space = self.batch.observation_space

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        return self.batch.reset(0, self.np_random)

    def step(self, action: np.ndarray):
        advanced = self.batch.advance([0], np.asarray(action)[None, :])
        return self.batch.finish(0, advanced[0], self.np_random)

    def render(self) -> np.ndarray | None:
        return self.image() if self.render_mode == "rgb_array" else None

    def image(self) -> np.ndarray:
        return self.batch.image(0)


class BurgersVectorEnv(BatchedVectorEnv):
    """`num_envs` Burgers envs stepped by one batched solver call; equal, bit for bit, to as many BurgersEnv seeded
    alike. Gymnasium's `vector_entry_point` of `LinguaFluid/Burgers-v0`."""

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 20}  # noqa: RUF012  (Gymnasium's own attribute)

    def __init__(
        self,
        num_envs: int = 1,
        *,
        max_episode_steps: int = 100,
        sensor_noise: float = 0.0,
        action_bound: float = 10.0,
        config: BurgersConfig | None = None,
        render_mode: str | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        self.batch = BurgersBatch(
            num_envs, max_steps=max_episode_steps, sensor_noise=sensor_noise, action_bound=action_bound, config=config
        )
        super().__init__(num_envs, self.batch.observation_space, self.batch.action_space, autoreset_mode)
        self.render_mode = render_mode
        self.generators = EnvGenerators(num_envs)

    def reset_env(self, env: int, seed: int | None, options: dict[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        return self.batch.reset(env, self.generators.for_episode(env, seed))

    def step_envs(self, actions: np.ndarray, stepping: np.ndarray) -> dict[int, Step]:
        envs = [int(env) for env in np.flatnonzero(stepping)]
        advanced = self.batch.advance(envs, actions[envs])
        rngs = self.generators.rngs
        return {env: self.batch.finish(env, u, rngs[env]) for env, u in zip(envs, advanced, strict=True)}

    def image(self, env: int = 0) -> np.ndarray:
        """One env's picture (what the single env's `image()` draws)."""
        return self.batch.image(env)

    def render(self) -> tuple[np.ndarray, ...] | None:
        return tuple(self.batch.image(env) for env in range(self.num_envs)) if self.render_mode else None
