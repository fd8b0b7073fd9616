"""`compare RUN...`: the paper's table from evaluated runs.

Per task: Kendall tau and Spearman rho (semantic vs physical reward, from the semantic run's rollouts), the
physical return of semantic-reward PPO (the paper's "R. Reward") and of physical-reward PPO ("T. PPO Reward").
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from linguafluid.trainer.evaluate import format_correlation, mean_defined


def load_evals(run_dirs: list[Path]) -> list[dict[str, Any]]:
    evals = []
    for run_dir in run_dirs:
        path = run_dir / "eval.json"
        if not path.exists():
            raise FileNotFoundError(
                f"{run_dir} has no eval.json: run `python -m linguafluid.trainer evaluate {run_dir}`"
            )
        evals.append(json.loads(path.read_text()))
    return evals


def paper_table(evals: list[dict[str, Any]]) -> str:
    header = "| task | tau | rho | semantic-PPO return | physical-PPO return |\n|---|---|---|---|---|"
    rows = []
    for task in sorted({e["task"] for e in evals}):
        semantic = [e for e in evals if e["task"] == task and e["reward"] == "semantic"]
        physical = [e for e in evals if e["task"] == task and e["reward"] == "physical"]
        correlations = semantic or physical
        tau = format_correlation(mean_defined(e["kendall_tau_mean"] for e in correlations))
        rho = format_correlation(mean_defined(e["spearman_rho_mean"] for e in correlations))
        rows.append(f"| {task} | {tau} | {rho} | {_returns(semantic)} | {_returns(physical)} |")
    return "\n".join([header, *rows])


def _returns(evals: list[dict[str, Any]]) -> str:
    if not evals:
        return "-"
    parts = [f"{e['physical_return_mean']:.1f} ± {e['physical_return_std']:.1f}" for e in evals]
    return "; ".join(parts) + (f" ({len(evals)} runs)" if len(evals) > 1 else "")
