"""The base of LinguaFluid's vector envs: N envs of one task stepped together, by one batched solver (Burgers, the
cylinder, the pendulum) or, in `SequentialVectorEnv`, as single Gymnasium envs in turn (an env without one).

A subclass holds the batch's state and says how to reset one env and how to step those that are stepping. This
class adds Gymnasium 1.x's vector conventions on top:
- autoreset per env. NEXT_STEP (Gymnasium's default): the step after an episode ends resets that env, ignores its
  action and reports reward 0. SAME_STEP: the env is reset within the step that ended it, its last observation and
  info under `infos["final_obs"]` and `infos["final_info"]` (what SB3 and our workers want).
- seeds as SyncVectorEnv hands them out: an int seeds env i with seed + i, a list gives one per env.
- infos as one dict of arrays, each with its `_key` mask.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

Step = tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]  # what Env.step returns


class EnvView:
    """One env of a batched vector env, seen as a single env by what only draws it (the dashboard's frames)."""

    def __init__(self, vector_env: BatchedVectorEnv, env: int) -> None:
        self.vector_env, self.env = vector_env, env

    @property
    def unwrapped(self) -> EnvView:
        return self

    def image(self) -> np.ndarray:
        return self.vector_env.image(self.env)


class EnvGenerators:
    """One random generator per env of a vector env whose envs draw randomness (Burgers' noise, the pendulum's
    start), as each single env has its np_random: seeded by a seeded reset, kept otherwise."""

    def __init__(self, num_envs: int) -> None:
        self.rngs = [seeding.np_random()[0] for _ in range(num_envs)]

    def for_episode(self, env: int, seed: int | None) -> np.random.Generator:
        """Env `env`'s generator for the episode a reset starts (reseeded where `seed` is given)."""
        if seed is not None:
            self.rngs[env], _ = seeding.np_random(seed)
        return self.rngs[env]


class BatchedVectorEnv(gym.vector.VectorEnv):
    def __init__(
        self,
        num_envs: int,
        single_observation_space: gym.spaces.Space[Any],
        single_action_space: gym.spaces.Space[Any],
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
    ) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}")
        mode = AutoresetMode(autoreset_mode)
        if mode is AutoresetMode.DISABLED:
            raise ValueError("autoreset_mode must be NEXT_STEP or SAME_STEP")
        if single_observation_space.shape is None:
            raise ValueError(
                f"observations of a {type(single_observation_space).__name__} cannot be stacked in one array"
            )
        self.num_envs = num_envs
        self.single_observation_space = single_observation_space
        self.single_action_space = single_action_space
        self.observation_space = batch_space(single_observation_space, num_envs)
        self.action_space = batch_space(single_action_space, num_envs)
        self.metadata = {**getattr(type(self), "metadata", {}), "autoreset_mode": mode}
        self.autoreset_mode = mode
        self._observations = np.zeros((num_envs, *single_observation_space.shape), dtype=single_observation_space.dtype)
        self._ended = np.zeros(num_envs, dtype=bool)
        self._everyone = np.ones(num_envs, dtype=bool)  # the stepping mask of a SAME_STEP step
        self._everyone.flags.writeable = False

    # --- what a subclass provides ---------------------------------------------------------------------------
    def image(self, env: int) -> np.ndarray:
        """One env's picture, as the single env's `image()` draws it."""
        raise NotImplementedError

    def env_view(self, env: int) -> EnvView:
        return EnvView(self, env)

    def reset_env(self, env: int, seed: int | None, options: dict[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        """Start a new episode in one env; `seed` is its seed for this episode (None: an autoreset, or a reset
        without seeds, which goes on with the env's own random state)."""
        raise NotImplementedError

    def step_envs(self, actions: np.ndarray, stepping: np.ndarray) -> dict[int, Step]:
        """Advance the envs where `stepping` is true by their rows of `actions`, in one solver call; the others'
        rows are to be ignored. Returns (observation, reward, terminated, truncated, info) per stepped env."""
        raise NotImplementedError

    # --- Gymnasium's VectorEnv ------------------------------------------------------------------------------
    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        options = dict(options or {})
        mask = np.asarray(options.pop("reset_mask", np.ones(self.num_envs, dtype=bool)), dtype=bool)
        if mask.shape != (self.num_envs,):
            raise ValueError(f"reset_mask must have shape ({self.num_envs},), got {mask.shape}")
        seeds = self._seeds(seed)
        infos: dict[str, Any] = {}
        for env in np.flatnonzero(mask):
            self._observations[env], info = self.reset_env(int(env), seeds[env], options)
            infos = self._add_info(infos, info, int(env))
        self._ended[mask] = False
        return self._observations.copy(), infos

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        actions = np.asarray(actions)
        if actions.shape != self.action_space.shape:
            raise ValueError(f"actions must have shape {self.action_space.shape}, got {actions.shape}")
        same_step = self.autoreset_mode is AutoresetMode.SAME_STEP
        # SAME_STEP has no env waiting for its reset: every env steps (a per-step cost, kept to Python bools)
        restarting = [False] * self.num_envs if same_step else self._ended.tolist()
        stepped = self.step_envs(actions, self._everyone if same_step else ~self._ended)
        rewards: list[SupportsFloat] = [0.0] * self.num_envs
        terminated, truncated = [False] * self.num_envs, [False] * self.num_envs
        infos: dict[str, Any] = {}
        for env in range(self.num_envs):
            if restarting[env]:
                self._observations[env], info = self.reset_env(env, None, {})
            else:
                self._observations[env], rewards[env], terminated[env], truncated[env], info = stepped[env]
                if same_step and (terminated[env] or truncated[env]):
                    final = {"final_obs": self._observations[env].copy(), "final_info": info}
                    infos = self._add_info(infos, final, env)
                    self._observations[env], info = self.reset_env(env, None, {})
            if info:  # an empty info adds nothing: most steps of most envs (a per-env cost on every step)
                infos = self._add_info(infos, info, env)
        ended = np.array(terminated, dtype=bool), np.array(truncated, dtype=bool)
        self._ended = ended[0] | ended[1]
        return self._observations.copy(), np.array(rewards, dtype=np.float64), ended[0], ended[1], infos

    def _seeds(self, seed: int | list[int | None] | None) -> list[int | None]:
        if seed is None:
            return [None] * self.num_envs
        if isinstance(seed, int | np.integer):
            return [int(seed) + env for env in range(self.num_envs)]
        if len(seed) != self.num_envs:
            raise ValueError(f"{len(seed)} seeds for {self.num_envs} envs")
        return list(seed)


class SequentialVectorEnv(BatchedVectorEnv):
    """Single Gymnasium envs stepped one after the other, for envs without a batched solver.

    The same results as Gymnasium's SyncVectorEnv, bit for bit, with less work around each step (no per-step
    dispatch over the spaces, no deep copy); a worker's step is a fraction of a millisecond, where that shows."""

    def __init__(
        self, env_fns: list[Callable[[], gym.Env]], autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP
    ) -> None:
        self.envs = [make() for make in env_fns]
        first = self.envs[0]
        super().__init__(len(self.envs), first.observation_space, first.action_space, autoreset_mode)

    def reset_env(self, env: int, seed: int | None, options: dict[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        return self.envs[env].reset(seed=seed, options=options or None)

    def step_envs(self, actions: np.ndarray, stepping: np.ndarray) -> dict[int, Step]:
        return {env: self.envs[env].step(actions[env]) for env, steps in enumerate(stepping.tolist()) if steps}

    def close_extras(self, **kwargs: Any) -> None:
        for env in self.envs:
            env.close()
