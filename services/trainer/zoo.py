"""PPO settings for Gymnasium ids that are not ours: RL-Baselines3-Zoo's tuned `hyperparams/ppo.yml` where it has
the id (the MuJoCo entries of its v3 ids for their v5), else the paper's (`PPOConfig`'s defaults) with its budget.

What the config format does not carry is left out, and said here: RL-Zoo's `normalize: true` (VecNormalize of
observations and rewards; a deferred semantic reward cannot be normalized at step time), its linear schedules
(`lin_X` becomes the constant X) and `ortho_init=False`.
"""

from __future__ import annotations

from typing import Any

# id -> (PPO settings, n_envs, timesteps)
ZOO_PPO: dict[str, tuple[dict[str, Any], int, int]] = {
    "CartPole-v1": (
        {
            "n_steps": 32,
            "batch_size": 256,
            "gae_lambda": 0.8,
            "gamma": 0.98,
            "n_epochs": 20,
            "ent_coef": 0.0,
            "learning_rate": 1e-3,
            "clip_range": 0.2,
        },
        8,
        100_000,
    ),
    "Acrobot-v1": (
        {"n_steps": 256, "gae_lambda": 0.94, "gamma": 0.99, "n_epochs": 4, "ent_coef": 0.0},
        16,
        1_000_000,
    ),
    "MountainCarContinuous-v0": (
        {
            "batch_size": 256,
            "n_steps": 8,
            "gamma": 0.9999,
            "learning_rate": 7.77e-05,
            "ent_coef": 0.00429,
            "clip_range": 0.1,
            "n_epochs": 10,
            "gae_lambda": 0.9,
            "max_grad_norm": 5.0,
            "vf_coef": 0.19,
            "use_sde": True,
            "log_std_init": -3.29,
        },
        1,
        20_000,
    ),
    "InvertedDoublePendulum-v5": (
        {
            "batch_size": 512,
            "n_steps": 128,
            "gamma": 0.98,
            "learning_rate": 0.000155454,
            "ent_coef": 1.05057e-06,
            "clip_range": 0.4,
            "n_epochs": 10,
            "gae_lambda": 0.8,
            "max_grad_norm": 0.5,
            "vf_coef": 0.695929,
        },
        1,
        1_000_000,
    ),
}


def zoo_ppo(env_id: str) -> tuple[dict[str, Any], int, int]:
    """(the PPO section of a config, n_envs, timesteps) for `env_id`: RL-Zoo's where listed, else the paper's."""
    from linguafluid.trainer.config import PPOConfig, TaskConfig

    settings, n_envs, timesteps = ZOO_PPO.get(env_id, ({}, 1, TaskConfig.model_fields["timesteps"].default))
    return PPOConfig(**settings).model_dump(), n_envs, timesteps
