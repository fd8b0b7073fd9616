"""Each task's panels of an evaluation rollout plot: what the state did and what the policy did. The trainer's
`plot_rollout` adds the reward panel below; the task registry (tasks.py) names each task's function."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from linguafluid.sim.trace import RolloutTrace
from matplotlib.axes import Axes
from matplotlib.figure import Figure

Panels = tuple[Figure, Axes]  # the figure, and its empty bottom axis for the rewards


def pendulum(trace: RolloutTrace) -> Panels:
    steps = trace.steps
    obs = np.asarray(trace.obs)
    figure, axes = plt.subplots(4, 1, figsize=(7, 8), sharex=True)
    axes[0].plot(steps, np.arctan2(obs[:, 1], obs[:, 0]))
    axes[0].set_ylabel("theta")
    axes[1].plot(steps, obs[:, 2])
    axes[1].set_ylabel("theta_dot")
    axes[2].plot(steps, np.asarray(trace.action)[:, 0])
    axes[2].set_ylabel("torque")
    return figure, axes[3]


def burgers(trace: RolloutTrace) -> Panels:
    steps = trace.steps
    field = np.array([info["state"] for info in trace.info])
    figure, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=False)
    image = axes[0].imshow(field.T, aspect="auto", origin="lower", cmap="RdBu_r", extent=(1, len(steps), 0, 1))
    figure.colorbar(image, ax=axes[0], label="u")
    axes[0].set_ylabel("x")
    axes[1].plot(steps, np.asarray(trace.action))
    axes[1].set_ylabel("actuators")
    return figure, axes[2]


def cylinder(trace: RolloutTrace) -> Panels:
    steps = trace.steps
    infos = trace.info
    figure, axes = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    for key, label in (("C_P", "total"), ("C_P_body", "semi-cylinder"), ("C_P_control", "control cylinder")):
        axes[0].plot(steps, [info[key] for info in infos], label=label)
    axes[0].axhline(0.0, color="grey", lw=0.8)
    axes[0].set_ylabel("C_P (drag > 0)")
    axes[0].legend(fontsize=8)
    axes[1].plot(steps, np.asarray(trace.action)[:, 0])
    axes[1].set_ylabel("xi")
    axes[2].plot(steps, [info["control_power"] for info in infos])
    axes[2].set_ylabel("control power")
    return figure, axes[3]


def rewards_only(trace: RolloutTrace) -> Panels:
    """For a task without panels of its own."""
    figure, axis = plt.subplots(1, 1, figsize=(7, 3))
    return figure, axis
