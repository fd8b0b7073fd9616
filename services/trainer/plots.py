"""PNG plots of a run: training curves, one evaluation rollout, and semantic vs physical reward."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from linguafluid.sim.trace import RolloutTrace


def plot_training_curves(run_dir: Path) -> Path | None:
    """Mean episode return (physical), mean semantic reward per step, and explained variance per rollout."""
    progress = run_dir / "progress.csv"
    if not progress.exists():
        return None
    with progress.open() as handle:
        rows = list(csv.DictReader(handle))
    if not rows:
        return None

    def column(name: str) -> tuple[np.ndarray, np.ndarray]:
        pairs = [(float(r["time/total_timesteps"]), float(r[name])) for r in rows if r.get(name) not in (None, "")]
        return (np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])) if pairs else (np.array([]),) * 2

    panels = [
        ("rollout/ep_rew_mean", "episode return (physical)"),
        ("rollout/semantic_reward_mean", "semantic reward per step"),
        ("train/explained_variance", "explained variance"),
    ]
    figure, axes = plt.subplots(len(panels), 1, figsize=(7, 7), sharex=True)
    for axis, (name, label) in zip(axes, panels, strict=True):
        x, y = column(name)
        axis.plot(x, y, marker="." if len(x) < 30 else None)
        axis.set_ylabel(label)
        axis.grid(alpha=0.3)
        if not len(x):
            axis.text(0.5, 0.5, "not logged in this run", ha="center", va="center", transform=axis.transAxes)
    axes[-1].set_xlabel("timesteps")
    figure.suptitle(run_dir.name, fontsize=9)
    return _save(figure, run_dir / "plots" / "training.png")


def rollout_figure(task: str, trace: RolloutTrace) -> Any:
    """The task's own panels (from the task registry), then physical and semantic reward per step: the figure."""
    from linguafluid.sim import panels
    from linguafluid.sim.tasks import TASKS

    semantic = np.asarray(trace.semantic)
    physical = np.asarray(trace.physical)
    steps = trace.steps
    own = TASKS[task].rollout_panels if task in TASKS else None
    figure, reward_axis = (own or panels.rewards_only)(trace)
    reward_axis.plot(steps, physical, label="physical", color="tab:blue")
    reward_axis.set_ylabel("physical reward", color="tab:blue")
    twin = reward_axis.twinx()
    twin.plot(steps, semantic, label="semantic", color="tab:orange")
    twin.set_ylabel("semantic reward", color="tab:orange")
    reward_axis.set_xlabel("step")
    figure.suptitle(f"{task}: one evaluation rollout", fontsize=10)
    return figure


def plot_rollout(task: str, trace: RolloutTrace, out_dir: Path) -> Path:
    """`rollout_figure`, saved as out_dir/rollout.png."""
    return _save(rollout_figure(task, trace), out_dir / "rollout.png")


def plot_scatter(semantic: np.ndarray, physical: np.ndarray, tau: float, rho: float, out_dir: Path) -> Path:
    figure, axis = plt.subplots(figsize=(5, 4))
    axis.scatter(physical, semantic, s=8, alpha=0.6)
    axis.set_xlabel("physical reward")
    axis.set_ylabel("semantic reward (cosine)")
    axis.set_title(f"Kendall tau {tau:.2f}, Spearman rho {rho:.2f}", fontsize=10)
    axis.grid(alpha=0.3)
    return _save(figure, out_dir / "scatter.png")


def _save(figure: Any, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def plot_prompt_candidates(candidates: list[Any], path: Path, limit: int = 12) -> Path:
    """Semantic vs physical reward per candidate (best first), flat ranges shaded: the paper's relationship figure."""
    shown = candidates[:limit]
    columns = min(3, len(shown))
    rows = -(-len(shown) // columns)
    figure, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.3 * rows), squeeze=False)
    for axis, candidate in zip(axes.flat, shown, strict=False):
        axis.scatter(candidate.physical, candidate.semantic, s=4, alpha=0.4)
        for low, high in candidate.analysis.flat_ranges:
            axis.axvspan(low, high, color="tab:red", alpha=0.15)
        tau = candidate.analysis.kendall_tau
        axis.set_title(
            f"{candidate.spec.name} ({candidate.served_model}, {candidate.spec.reward_transform.kind})\n"
            f"tau {tau:.2f}, {candidate.verdict}",
            fontsize=8,
        )
        axis.set_xlabel("physical reward", fontsize=8)
        axis.set_ylabel("semantic reward", fontsize=8)
        axis.tick_params(labelsize=7)
    for axis in list(axes.flat)[len(shown) :]:
        axis.axis("off")
    return _save(figure, path)


def plot_prompt_profiles(candidates: list[Any], path: Path, limit: int = 24) -> Path:
    """One panel per candidate: its reward against each state coordinate (the others at the goal), over the
    coordinate's range; the goal's reward dashed, the rest state's dotted."""
    shown = [c for c in candidates if c.profiles][:limit]
    columns = min(4, len(shown))
    rows = -(-len(shown) // columns)
    figure, axes = plt.subplots(rows, columns, figsize=(3.6 * columns, 2.7 * rows), squeeze=False)
    for axis, candidate in zip(axes.flat, shown, strict=False):
        for profile in candidate.profiles:
            values = np.asarray(profile.values)
            position = (values - values.min()) / (np.ptp(values) or 1.0)
            axis.plot(position, profile.rewards, lw=1.0, label=profile.coordinate)
        if candidate.attractor is not None:
            axis.axhline(candidate.attractor.goal_reward, color="tab:green", ls="--", lw=0.8)
            axis.axhline(candidate.attractor.rest_reward, color="tab:red", ls=":", lw=1.0)
        axis.set_title(f"{candidate.spec.name}: {candidate.verdict}", fontsize=8)
        axis.tick_params(labelsize=7)
        axis.grid(alpha=0.3)
    for axis in list(axes.flat)[len(shown) :]:
        axis.axis("off")
    axes[0][0].legend(fontsize=7)
    figure.supxlabel("coordinate, from the low to the high end of its range (others at the goal)", fontsize=9)
    figure.suptitle("reward profiles; dashed: the goal's reward, dotted: the rest state's", fontsize=10)
    return _save(figure, path)
