"""Gymnasium envs of LinguaFluid. Each task's module (`linguafluid.sim.tasks.<name>`) registers its ids, with
their episode length (`max_episode_steps`) and a `vector_entry_point`, so
`gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")` builds N envs on one batched solver;
importing `linguafluid` registers them all. controlgym's PDE envs are registered from here (`controlgym/<Name>-v0`).
"""

from __future__ import annotations

import importlib.util

from gymnasium.envs.registration import register, registry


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
