"""Gymnasium envs of LinguaFluid; importing this package registers their ids.

Each id is registered with its episode length (`max_episode_steps`) and a `vector_entry_point`, so
`gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")` builds N envs on one batched solver.
"""

from __future__ import annotations

import importlib.util
from typing import NamedTuple

from gymnasium.envs.registration import register, registry


class Registration(NamedTuple):
    entry_point: str
    vector_entry_point: str
    kwargs: dict[str, object]  # the keyword arguments that make this version
    max_episode_steps: int


_CYLINDER = "linguafluid.sim.envs.cylinder:CylinderWakeEnv"
_CYLINDER_VECTOR = "linguafluid.sim.envs.cylinder:CylinderWakeVectorEnv"
ENV_IDS: dict[str, Registration] = {
    "LinguaFluid/Burgers-v0": Registration(
        "linguafluid.sim.envs.burgers:BurgersEnv", "linguafluid.sim.envs.burgers:BurgersVectorEnv", {}, 100
    ),
    "LinguaFluid/CylinderWake-v0": Registration(_CYLINDER, _CYLINDER_VECTOR, {"geometry": "v0"}, 30),
    "LinguaFluid/CylinderWake-v1": Registration(_CYLINDER, _CYLINDER_VECTOR, {"geometry": "v1"}, 30),
    # v2's control problem: a window long enough for the controlled wake to settle (tU/D 2.1 to 14.1; the paper's
    # 1.5 D/U window ends inside the start-up transient), 120 decisions of 0.1 D/U, and a range that holds the
    # zero-power point (xi about 20) with room above it, the warm-ups xi0 = 0 and 6 inside (cylinder-horizon.md).
    "LinguaFluid/CylinderWake-v2": Registration(
        _CYLINDER,
        _CYLINDER_VECTOR,
        {"geometry": "v2", "xi_range": (-4.0, 24.0), "control_steps": 120, "control_interval": 0.1},
        120,
    ),
}


def register_envs() -> None:
    """Register every LinguaFluid id (idempotent); also Gymnasium's plugin hook for `gymnasium.make`."""
    for env_id, entry in ENV_IDS.items():
        if env_id not in registry:
            register(
                id=env_id,
                entry_point=entry.entry_point,
                vector_entry_point=entry.vector_entry_point,
                kwargs=entry.kwargs,
                max_episode_steps=entry.max_episode_steps,
            )
    register_controlgym_envs()


def register_controlgym_envs() -> None:
    """`controlgym/<Name>-v0` for each of controlgym's PDE envs, where controlgym is installed (nothing of it is
    imported until an env is made). Their time limit is their own `n_steps` (a make argument), so no TimeLimit."""
    if importlib.util.find_spec("controlgym") is None:
        return
    from linguafluid.sim.envs.controlgym_pde import DEFAULT_SIZES, ID_PREFIX, PDE_ENVS

    for name, pde_id in PDE_ENVS.items():
        env_id = f"{ID_PREFIX}{name}-v0"
        if env_id not in registry:
            register(
                id=env_id,
                entry_point="linguafluid.sim.envs.controlgym_pde:ControlgymPDEEnv",
                kwargs={"pde_id": pde_id, **DEFAULT_SIZES[name]},
            )


register_envs()
