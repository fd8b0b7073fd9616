"""N envs of one task stepped together, with SB3 VecEnv auto-reset semantics, on a Gymnasium vector env.

The vector env autoresets in Gymnasium's SAME_STEP mode: an env whose episode ended is reset within the step, its
last observation and info under `final_obs` / `final_info`. That is SB3's convention (DummyVecEnv's), which the
workers serve: the reset observation in place, the terminal observation and the terminal step's info beside it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from linguafluid.proto.step_reply import BatchStep
from linguafluid.sim.envs.vector import BatchedVectorEnv


def env_infos(infos: dict[str, Any], num_envs: int) -> list[dict[str, Any]]:
    """A vector env's infos (arrays with `_key` masks, nested dicts alike) as one dict per env."""
    per_env: list[dict[str, Any]] = [{} for _ in range(num_envs)]
    for key, value in infos.items():
        if key.startswith("_") or key in ("final_obs", "final_info"):
            continue
        mask = infos.get(f"_{key}", np.ones(num_envs, dtype=bool))
        nested = env_infos(value, num_envs) if isinstance(value, dict) else None
        for env in np.flatnonzero(mask):
            per_env[env][key] = nested[env] if nested is not None else _item(value[env])
    return per_env


def sb3_infos(
    infos: list[dict[str, Any]],
    terminated: Sequence[bool] | np.ndarray,
    truncated: Sequence[bool] | np.ndarray,
    terminal_observations: np.ndarray,
) -> tuple[np.ndarray, list[dict[str, Any]]]:
    """SB3's dones and infos from one step of N envs, as DummyVecEnv writes them: `TimeLimit.truncated`, and the
    episode's last observation as `terminal_observation` where it ended. Local and remote training both use it.
    The info dicts are fresh per step and are completed in place (this runs on every step)."""
    dones = np.zeros(len(infos), dtype=bool)
    for env, info in enumerate(infos):
        ended_by_limit = bool(truncated[env])
        info["TimeLimit.truncated"] = ended_by_limit and not terminated[env]
        if terminated[env] or ended_by_limit:
            dones[env] = True
            info["terminal_observation"] = terminal_observations[env]
    return dones, infos


def _item(value: Any) -> Any:
    """numpy scalars as Python numbers (what a single env's info holds); arrays stay arrays."""
    return value.item() if isinstance(value, np.generic) else value


class EnvBatch:
    """Steps a SAME_STEP vector env and hands its results out per env (SimTask.make_vec builds one)."""

    def __init__(self, vector_env: gym.vector.VectorEnv) -> None:
        if vector_env.metadata.get("autoreset_mode") is not AutoresetMode.SAME_STEP:
            raise ValueError("an EnvBatch needs a vector env in Gymnasium's SAME_STEP autoreset mode")
        self.vector_env = vector_env
        self.observation_space = vector_env.single_observation_space
        self.action_space = vector_env.single_action_space

    def __len__(self) -> int:
        return self.vector_env.num_envs

    def first_env(self) -> Any:
        """The first env as a single env, for pictures: SequentialVectorEnv's own, or a batched env's view of it."""
        envs = getattr(self.vector_env, "envs", None)
        if envs is not None:
            return envs[0]
        batched = self.vector_env.unwrapped
        if not isinstance(batched, BatchedVectorEnv):
            raise TypeError(f"{type(batched).__name__} has neither single envs nor views of them")
        return batched.env_view(0)

    def reset(self, seeds: list[int] | None = None) -> tuple[np.ndarray, list[dict[str, Any]]]:
        # (a seed per env, as Gymnasium's vector envs take them; its annotation says one int)
        observations, infos = self.vector_env.reset(seed=seeds)  # type: ignore[arg-type]
        return observations, env_infos(infos, len(self))

    def step(self, actions: np.ndarray) -> BatchStep:
        observations, rewards, terminated, truncated, infos = self.vector_env.step(actions)
        per_env = env_infos(infos, len(self)) if infos else [{} for _ in range(len(self))]
        terminal = observations  # rows are read only where an episode ended: a copy only then (a step's hot path)
        if "_final_obs" in infos:
            terminal = observations.copy()
            final_infos = env_infos(infos["final_info"], len(self))
            for env in np.flatnonzero(infos["_final_obs"]):
                terminal[env] = infos["final_obs"][env]
                per_env[env] = final_infos[env]  # the ended step's info, not the new episode's
        return BatchStep(
            observations=observations,
            rewards=np.asarray(rewards, dtype=np.float64),
            terminated=np.asarray(terminated, dtype=bool),
            truncated=np.asarray(truncated, dtype=bool),
            terminal_observations=terminal,
            infos=per_env,
        )

    def close(self) -> None:
        self.vector_env.close()
