"""Gymnasium envs of LinguaFluid; importing this package registers their ids."""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

ENV_IDS = {
    "LinguaFluid/Burgers-v0": "linguafluid.sim.envs.burgers:BurgersEnv",
    "LinguaFluid/CylinderWake-v0": "linguafluid.sim.envs.cylinder:CylinderWakeEnv",
}


def register_envs() -> None:
    """Register every LinguaFluid id (idempotent); also Gymnasium's plugin hook for `gymnasium.make`."""
    for env_id, entry_point in ENV_IDS.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry_point)


register_envs()
