"""Gymnasium envs of LinguaFluid; importing this package registers their ids."""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

_CYLINDER = "linguafluid.sim.envs.cylinder:CylinderWakeEnv"
# id -> (entry point, the keyword arguments that make this version)
ENV_IDS: dict[str, tuple[str, dict[str, object]]] = {
    "LinguaFluid/Burgers-v0": ("linguafluid.sim.envs.burgers:BurgersEnv", {}),
    "LinguaFluid/CylinderWake-v0": (_CYLINDER, {"geometry": "v0"}),
    "LinguaFluid/CylinderWake-v1": (_CYLINDER, {"geometry": "v1"}),
    # v2's control problem: a window long enough for the controlled wake to settle (tU/D 2.1 to 14.1; the paper's
    # 1.5 D/U window ends inside the start-up transient), 120 decisions of 0.1 D/U, and a range that holds the
    # zero-power point (xi about 20) with room above it, the warm-ups xi0 = 0 and 6 inside (cylinder-horizon.md).
    "LinguaFluid/CylinderWake-v2": (
        _CYLINDER,
        {"geometry": "v2", "xi_range": (-4.0, 24.0), "control_steps": 120, "control_interval": 0.1},
    ),
}


def register_envs() -> None:
    """Register every LinguaFluid id (idempotent); also Gymnasium's plugin hook for `gymnasium.make`."""
    for env_id, (entry_point, kwargs) in ENV_IDS.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry_point, kwargs=kwargs)


register_envs()
