"""Where an unfinished cylinder run stands: one deterministic episode of a checkpoint's policy from each warm-up,
scored as issue "The drag task for real" scores a finished one, beside the open-loop baselines.

Per checkpoint and warm-up xi0: the physical return, the late C_P (the mean over the last 10 control steps), and
the policy's actions in xi (mean, range, and the share of steps within 1% of the range of a bound). The baselines
come from docs/results/cylinder-v2-open-loop/results.json (`bench/cylinder_open_loop.py`): the best constant action
and the best case of all, from the same warm-up. Appends a markdown table to --out.

    python bench/cylinder_checkpoints.py docs/results/unfinished/cylinder__semantic__0__*/ [--xi0 0 6] [--all]
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np
from linguafluid.trainer.config import load_config
from linguafluid.trainer.envs import make_env
from linguafluid.trainer.evaluate import load_policy, rollout

ROOT = Path(__file__).resolve().parents[1]
OPEN_LOOP = ROOT / "docs" / "results" / "cylinder-v2-open-loop" / "results.json"
TAIL = 10  # the "late C_P": the mean over the last 10 control steps
AT_BOUND = 0.01  # an action within 1% of the range of a bound counts as at it


def checkpoints(run: Path, every: bool) -> list[Path]:
    """The run's checkpoints, oldest first (only the latest unless `every`)."""
    found = sorted(run.glob("checkpoints/rl_model_*_steps.zip"), key=lambda p: int(re.findall(r"\d+", p.name)[-1]))
    if not found:
        raise SystemExit(f"{run}: no checkpoints/rl_model_<steps>_steps.zip")
    return found if every else found[-1:]


def open_loop_baselines(xi0: float) -> dict[str, tuple[str, float]]:
    """{"best constant": (case, return), "best case": (case, return)} from the same warm-up, where measured."""
    if not OPEN_LOOP.exists():
        return {}
    cases = [c for c in json.loads(OPEN_LOOP.read_text())["cases"] if float(c["xi0"]) == xi0]
    constants = [c for c in cases if ":" not in c["case"]]
    best = {}
    if constants:
        top = max(constants, key=lambda c: c["return"])
        best["best constant"] = (top["case"], top["return"])
    if cases:
        top = max(cases, key=lambda c: c["return"])
        best["best case"] = (top["case"], top["return"])
    return best


def score(run: Path, checkpoint: Path, xi0: float) -> dict[str, float]:
    config = load_config(run / "config.yaml")
    env = make_env(config, xi0=xi0)
    try:
        trace = rollout(load_policy(checkpoint), env, seed=0)
    finally:
        env.close()
    low, high = env.unwrapped.action_space.low.item(), env.unwrapped.action_space.high.item()
    actions = np.concatenate([np.ravel(a) for a in trace["action"]])
    near = AT_BOUND * (high - low)
    cp = np.array([info["C_P"] for info in trace["info"]])
    return {
        "return": float(np.sum(trace["physical"])),
        "late_cp": float(cp[-TAIL:].mean()),
        "xi_mean": float(actions.mean()),
        "xi_min": float(actions.min()),
        "xi_max": float(actions.max()),
        "at_bound": float(np.mean((actions <= low + near) | (actions >= high - near))),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", type=Path, help="run folders with checkpoints/ and config.yaml")
    parser.add_argument("--xi0", nargs="+", type=float, default=[0.0, 6.0], help="warm-ups to start from")
    parser.add_argument("--all", action="store_true", help="every checkpoint, not only the latest")
    parser.add_argument("--out", type=Path, default=None, help="append the markdown table here")
    args = parser.parse_args()
    header = "| run | steps | xi0 | return | late C_P | xi mean (min-max) | at a bound | open loop, same xi0 |"
    lines = [header, "|---|---|---|---|---|---|---|---|"]
    print(header)
    for run in args.runs:
        for checkpoint in checkpoints(run, args.all):
            steps = int(re.findall(r"\d+", checkpoint.name)[-1])
            for xi0 in args.xi0:
                row = score(run, checkpoint, xi0)
                baselines = "; ".join(f"{k} {case}: {ret:.2f}" for k, (case, ret) in open_loop_baselines(xi0).items())
                line = (
                    f"| {run.name} | {steps:,} | {xi0:g} | {row['return']:.2f} | {row['late_cp']:+.3f} | "
                    f"{row['xi_mean']:.1f} ({row['xi_min']:.1f}-{row['xi_max']:.1f}) | {row['at_bound']:.0%} | "
                    f"{baselines or 'not measured'} |"
                )
                lines.append(line)
                print(line, flush=True)
    if args.out is not None:
        with args.out.open("a") as file:
            file.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
