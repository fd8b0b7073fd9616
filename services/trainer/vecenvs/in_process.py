"""In-process envs for SB3 (`linguafluid train --local`): the task's own vector env, the one its workers serve
(`SimTask.make_vec`), behind SB3's VecEnv interface. Local and remote training thus step the same env stack, and
turn its results into SB3's infos with the same function (`linguafluid.sim.batch.sb3_infos`)."""

from __future__ import annotations

import numpy as np
from linguafluid.sim.batch import EnvBatch, sb3_infos
from linguafluid.trainer.vecenvs.base import OpaqueVecEnv
from stable_baselines3.common.vec_env.base_vec_env import VecEnvObs, VecEnvStepReturn


class LocalVecEnv(OpaqueVecEnv):
    def __init__(self, batch: EnvBatch) -> None:
        self.batch = batch
        super().__init__(len(batch), batch.observation_space, batch.action_space)
        self._actions: np.ndarray | None = None

    def reset(self) -> VecEnvObs:
        observations, infos = self.batch.reset(self._seeds_for_reset())
        self.reset_infos = infos
        self._reset_seeds()
        self._reset_options()
        return observations

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> VecEnvStepReturn:
        if self._actions is None:
            raise RuntimeError("step_wait without step_async")
        result = self.batch.step(self._actions)
        self._actions = None
        dones, infos = sb3_infos(result.infos, result.terminated, result.truncated, result.terminal_observations)
        return result.observations, result.rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.batch.close()
