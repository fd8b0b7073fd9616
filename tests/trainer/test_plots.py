"""Rollout plots draw each task's own quantities from a real rollout of its env."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from linguafluid.sim.tasks import TASKS
from linguafluid.trainer.plots import plot_rollout


@pytest.mark.parametrize("task", sorted(TASKS))
def test_rollout_plot_of_a_real_rollout(task: str, tmp_path: Path) -> None:
    env = TASKS[task].make()
    obs, info = env.reset(seed=0)
    trace: dict[str, list] = {"obs": [], "action": [], "physical": [], "info": [], "semantic": []}
    for _ in range(4):
        action = env.action_space.sample()
        obs, reward, _, _, info = env.step(action)
        for key, value in (("obs", obs), ("action", action), ("physical", reward), ("info", info), ("semantic", 0.5)):
            trace[key].append(value)
    path = plot_rollout(task, trace, tmp_path)
    assert path.exists() and path.stat().st_size > 10_000
    env.close()
    assert np.isfinite(trace["physical"]).all()
