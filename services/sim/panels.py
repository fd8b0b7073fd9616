"""The evaluation rollout plot's figure: a task's panels (its record's `rollout_panels`, which draw what the state
and the policy did) above the reward panel that the trainer's `plot_rollout` fills. Importing this module imports
matplotlib (Agg): a task module imports it inside its panels function, so a worker never does."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from linguafluid.sim.trace import RolloutTrace
from matplotlib.axes import Axes
from matplotlib.figure import Figure

Panels = tuple[Figure, Axes]  # the figure, and its empty bottom axis for the rewards


def stacked(rows: int, height: float, *, sharex: bool = True) -> tuple[Figure, np.ndarray]:
    """A figure of `rows` axes one above the other, 7 wide: the last is the reward panel."""
    figure, axes = plt.subplots(rows, 1, figsize=(7, height), sharex=sharex)
    return figure, np.atleast_1d(axes)


def rewards_only(trace: RolloutTrace) -> Panels:
    """For a task without panels of its own."""
    figure, axis = plt.subplots(1, 1, figsize=(7, 3))
    return figure, axis
