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
