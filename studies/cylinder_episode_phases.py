"""Where in the episode a cylinder policy gains or loses its return: one deterministic episode per policy and warm-up,
split into quarters of the control horizon.

Per quarter: the physical reward summed (-|C_P| per step), the mean action xi and the mean C_P. Two policies of one
run side by side show which part of the episode a change in return comes from: the approach (the first half, while
the wake still sheds) or the hold (the late C_P, the issue's target).

A policy is RUN (its model.zip, or its latest checkpoint while unfinished) or RUN@STEPS (checkpoint
checkpoints/rl_model_<STEPS>_steps.zip). With --open-loop CASE..., the open-loop study's episodes of those cases
("20", "10:20,22"; docs/results/cylinder-v2-open-loop/results.json, `studies/cylinder_open_loop.py`) from the same
warm-ups are split the same way, beside the policies. With --then K,XI... each policy also runs a hybrid episode per
K,XI: its own actions for the first K control steps, then XI held to the end (how much its opening is worth under
the best constant's hold). Writes a markdown table to --out and the traces to --json.

    python -m studies.cylinder_episode_phases RUN@17280 RUN@32160 --xi0 0 6 --open-loop 20 24 \\
        --out docs/results/cylinder-v2-training/phases.md --json docs/results/cylinder-v2-training/phases.json
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from linguafluid.sim.trace import RolloutTrace

from bench._results import save_results
from studies.cylinder_checkpoints import checkpoints, policy_steps, run_label
from studies.cylinder_open_loop import recorded_cases, schedule
from studies.drag_scores import score_policy

PHASES = 4
CELLS = (("reward", ".2f"), ("xi", ".1f"), ("C_P", ".3f"))  # per-quarter columns and their format


def resolve(policy: str) -> tuple[Path, Path]:
    """(run folder, policy file) of "RUN" or "RUN@STEPS"."""
    run, _, steps = policy.partition("@")
    folder = Path(run)
    if not steps:
        return folder, checkpoints(folder, every=False)[0]
    if not steps.isdigit():
        raise SystemExit(f"{policy!r}: a policy is RUN or RUN@STEPS, STEPS a checkpoint's step count")
    path = folder / "checkpoints" / f"rl_model_{steps}_steps.zip"
    if not path.exists():
        raise SystemExit(f"{path}: no such checkpoint")
    return folder, path


def open_loop_trace(case: str, xi0: float) -> RolloutTrace:
    """The open-loop study's episode of `case` from warm-up xi0 as a rollout trace: its C_P per step, the physical
    reward -|C_P| and the schedule's xi."""
    found = [recorded for recorded in recorded_cases(xi0) if recorded["case"] == case]
    if not found:
        raise SystemExit(f"the open-loop study has no case {case!r} from xi0 = {xi0:g} (studies/cylinder_open_loop.py)")
    first, switch, second = schedule(case)
    cp = [float(value) for value in found[0]["C_P"]]
    return RolloutTrace(
        physical=[-abs(value) for value in cp],
        action=[np.array([first if step < switch else second]) for step in range(len(cp))],
        info=[{"C_P": value} for value in cp],
    )


def step_series(trace: RolloutTrace) -> dict[str, np.ndarray]:
    """A trace's physical reward, mean xi and C_P per control step."""
    return {
        "reward": np.asarray(trace.physical, dtype=float),
        "xi": np.array([np.ravel(a).mean() for a in trace.action]),
        "C_P": np.array([info["C_P"] for info in trace.info], dtype=float),
    }


def phases(series: dict[str, np.ndarray], parts: int = PHASES) -> list[dict[str, float]]:
    """The episode (`step_series`) cut into `parts` equal runs of control steps: each one's reward sum, mean xi
    and mean C_P."""
    return [
        {
            "reward": float(series["reward"][i].sum()),
            "xi": float(series["xi"][i].mean()),
            "C_P": float(series["C_P"][i].mean()),
        }
        for i in np.array_split(np.arange(len(series["reward"])), parts)
    ]


def hold_after(text: str) -> tuple[int, float]:
    """--then's "K,XI" as (K, XI)."""
    try:
        steps, xi = text.split(",")
        return int(steps), float(xi)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--then is K,XI (K control steps of the policy, then XI), not {text!r}"
        ) from None


def episodes_to_split(
    policies: list[str], cases: list[str], warm_ups: list[float], then: list[tuple[int, float]] | None = None
):
    """(label, steps, run, xi0, trace) per policy and warm-up (one deterministic episode each, then a hybrid one per
    (K, XI) of `then`), then per open-loop case and warm-up."""
    for policy in policies:
        run, path = resolve(policy)
        steps = policy_steps(run, path)
        for xi0 in warm_ups:
            yield run_label(run), steps, run.name, xi0, score_policy(run, path, xi0)[1]
            for hold in then or []:
                label = f"{run_label(run)}, {hold[0]} steps then xi {hold[1]:g}"
                yield label, steps, run.name, xi0, score_policy(run, path, xi0, hold=hold)[1]
    for case in cases:
        for xi0 in warm_ups:
            yield f"open loop, xi {case}", None, None, xi0, open_loop_trace(case, xi0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("policies", nargs="*", help="RUN or RUN@STEPS")
    parser.add_argument("--open-loop", nargs="+", default=[], help="open-loop cases to split beside them")
    parser.add_argument(
        "--then", type=hold_after, nargs="+", default=[], metavar="K,XI", help="also each policy for K steps, then XI"
    )
    parser.add_argument("--xi0", nargs="+", type=float, default=[0.0, 6.0], help="warm-ups to start from")
    parser.add_argument("--out", type=Path, default=None, help="write the markdown table here")
    parser.add_argument("--json", type=Path, default=None, help="write the scores and per-step traces here")
    args = parser.parse_args()
    if not args.policies and not args.open_loop:
        parser.error("give policies (RUN or RUN@STEPS) or --open-loop cases")
    quarters = " / ".join(f"Q{q + 1}" for q in range(PHASES))
    lines = [
        f"| policy | steps | xi0 | return | reward ({quarters}) | mean xi ({quarters}) | mean C_P ({quarters}) |",
        "|---|---|---|---|---|---|---|",
    ]
    print("\n".join(lines), flush=True)
    episodes = []
    for label, steps, run_name, xi0, trace in episodes_to_split(args.policies, args.open_loop, args.xi0, args.then):
        series = step_series(trace)
        parts = phases(series)
        total = float(series["reward"].sum())
        cells = [" / ".join(f"{p[key]:{fmt}}" for p in parts) for key, fmt in CELLS]
        shown = "-" if steps is None else f"{steps:,}"
        line = f"| {label} | {shown} | {xi0:g} | {total:.2f} | " + " | ".join(cells) + " |"
        lines.append(line)
        print(line, flush=True)
        episodes.append(
            {
                "run": run_name,
                "label": label,
                "steps": steps,
                "xi0": xi0,
                "return": total,
                "phases": parts,
                "xi": series["xi"].tolist(),
                "C_P": series["C_P"].tolist(),
            }
        )
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text("\n".join(lines) + "\n")
    if args.json is not None:
        save_results(args.json, episodes=episodes)


if __name__ == "__main__":
    sys.exit(main())
