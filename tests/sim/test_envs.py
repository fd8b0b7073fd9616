"""Every registered LinguaFluid id, and every task a worker hosts, passes Gymnasium's env checker."""

from __future__ import annotations

import gymnasium as gym
import pytest
from gymnasium.utils.env_checker import check_env
from linguafluid.sim.tasks import ENV_IDS, TASKS


@pytest.mark.parametrize("env_id", sorted({*ENV_IDS, *(task.env_id for task in TASKS.values())}))
def test_check_env(env_id: str) -> None:
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    observation, _ = env.reset(seed=0)
    assert observation.dtype == env.observation_space.dtype
    assert env.observation_space.dtype.name == "float32" and env.action_space.dtype.name == "float32"
    env.close()


def test_make_works_by_id_after_importing_linguafluid_only() -> None:
    import subprocess
    import sys

    code = "import linguafluid, gymnasium; print(gymnasium.make('LinguaFluid/Burgers-v0').observation_space.shape)"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and result.stdout.strip() == "(10,)", result.stderr
