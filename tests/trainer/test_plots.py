"""Rollout plots draw each task's own quantities from a real rollout of its env."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from linguafluid.sim.tasks import TASKS
from linguafluid.sim.trace import RolloutTrace
from linguafluid.trainer.plots import plot_rollout, rollout_figure
from PIL import Image


@pytest.mark.parametrize("task", sorted(TASKS))
def test_rollout_plot_of_a_real_rollout(task: str, tmp_path: Path) -> None:
    """The figure draws this rollout: its physical and semantic rewards step by step, below the task's own panels,
    and the PNG written is a figure of that size."""
    env = TASKS[task].make()
    obs, info = env.reset(seed=0)
    trace = RolloutTrace()
    for _ in range(4):
        action = env.action_space.sample()
        obs, reward, _, _, info = env.step(action)
        trace.obs.append(obs)
        trace.action.append(np.asarray(action))
        trace.physical.append(float(reward))
        trace.info.append(info)
    trace.semantic = 0.1 * np.arange(4) - 0.05
    env.close()
    figure = rollout_figure(task, trace)
    path = plot_rollout(task, trace, tmp_path)
    lines = {tuple(np.round(line.get_ydata(), 9)) for axis in figure.axes for line in axis.get_lines()}
    assert tuple(np.round(trace.physical, 9)) in lines, "the physical reward per step"
    assert tuple(np.round(trace.semantic, 9)) in lines, "the semantic reward per step"
    assert len(figure.axes) >= 3, "the task's own panels above the two reward axes"
    assert task in figure.get_suptitle()
    width, height = (figure.get_size_inches() * 110).round().astype(int)
    assert Image.open(path).size == (width, height)
