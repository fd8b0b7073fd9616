"""RL-Zoo's `normalize: true` (a config's `ppo.normalize`): SB3's VecNormalize around a run's envs, of the
observations always and of the rewards where the run trains on the physical reward (a semantic reward is a cosine
of unit scale, scored after the step). Its statistics are saved beside model.zip as vecnormalize.pkl, at each
checkpoint and at the end, and every policy loaded from a run folder applies them (`load_policy`); by hand:
`VecNormalize.load("vecnormalize.pkl", venv)` with `venv.training = False` and `venv.norm_reward = False`."""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

STATISTICS_FILE = "vecnormalize.pkl"


def normalized_env(venv: VecEnv, *, gamma: float, rewards: bool, statistics: Path | None = None) -> VecNormalize:
    """`venv` normalized; from saved `statistics` where they exist (a resumed run goes on with its own)."""
    if statistics is not None and statistics.exists():
        env = VecNormalize.load(str(statistics), venv)
        env.training = True
        return env
    return VecNormalize(venv, norm_obs=True, norm_reward=rewards, gamma=gamma)


def save_statistics(env: VecEnv, run_dir: Path) -> None:
    if isinstance(env, VecNormalize):
        env.save(str(run_dir / STATISTICS_FILE))


class NormalizedPolicy:
    """A policy trained on normalized observations, acting on raw ones: SB3's `predict`, the statistics applied
    first (frozen: evaluating a policy never changes them)."""

    def __init__(self, model: Any, statistics: Path) -> None:
        with statistics.open("rb") as file:
            self.normalizer: VecNormalize = pickle.load(file)
        self.normalizer.training = False
        self.model = model

    def predict(self, obs: np.ndarray, deterministic: bool = False) -> tuple[np.ndarray, Any]:
        return self.model.predict(self.normalizer.normalize_obs(obs), deterministic=deterministic)

    def __getattr__(self, name: str) -> Any:  # observation_space, policy, ...: the model's
        return getattr(self.model, name)
