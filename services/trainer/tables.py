"""Markdown rows of evaluation results, as `evaluate` prints them and `compare` builds the paper's table."""

from __future__ import annotations

from typing import Any


def format_correlation(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.2f}"


def markdown_row(result: dict[str, Any]) -> str:
    return (
        f"| {result['task']} | {result['reward']} | {format_correlation(result['kendall_tau_mean'])} | "
        f"{format_correlation(result['spearman_rho_mean'])} | {result['physical_return_mean']:.1f} ± "
        f"{result['physical_return_std']:.1f} | {result['episodes']} | {result['timesteps']} |"
    )


def baselines_line(result: dict[str, Any]) -> str:
    """What the policy's return compares with: the zero action's and random actions' on its first seeds."""
    baselines = result.get("baselines") or {}
    parts = [f"{name} action {value:.1f}" for name, value in baselines.items()]
    return f"baselines (the same seeds): {', '.join(parts)}" if parts else "baselines: none taken"
