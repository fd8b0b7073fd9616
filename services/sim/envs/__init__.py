"""Gymnasium envs of LinguaFluid; importing this package registers their ids."""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

_CYLINDER = "linguafluid.sim.envs.cylinder:CylinderWakeEnv"
# id -> (entry point, the keyword arguments that make this version)
ENV_IDS: dict[str, tuple[str, dict[str, object]]] = {
    "LinguaFluid/Burgers-v0": ("linguafluid.sim.envs.burgers:BurgersEnv", {}),
    "LinguaFluid/CylinderWake-v0": (_CYLINDER, {"geometry": "v0"}),
    "LinguaFluid/CylinderWake-v1": (_CYLINDER, {"geometry": "v1"}),
}


def register_envs() -> None:
    """Register every LinguaFluid id (idempotent); also Gymnasium's plugin hook for `gymnasium.make`."""
    for env_id, (entry_point, kwargs) in ENV_IDS.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry_point, kwargs=kwargs)


register_envs()
