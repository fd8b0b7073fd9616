"""Where an unfinished cylinder run stands: one deterministic episode of a checkpoint's policy from each warm-up,
scored as issue "The drag task for real" scores a finished one, beside the open-loop baselines.

Per checkpoint and warm-up xi0: the scores of `studies.drag_scores` (the physical return, the late C_P,
the policy's actions in xi and the share of steps at a bound). The baselines
come from docs/results/cylinder-v2-open-loop/results.json (`studies/cylinder_open_loop.py`): the best constant action
and the best case of all, from the same warm-up. Appends a markdown table to --out. A finished run (with model.zip)
is scored on model.zip.

With --embedder URL, also the episode's semantic return under the run's own reward (its config's spec, as
`linguafluid evaluate` scores it): whether training still climbs its own reward where the physical return stalls.

With --record FILE.json, each row also goes into that ledger of checkpoint scores (one row per run, steps and
xi0; a re-score replaces its row), and with --history FILE.png the whole ledger is drawn: the deterministic return
against training steps, per warm-up, a line per run, beside the open-loop baselines (a return below -60 sits on
the axis' floor, labelled with its value). The committed ledger is
docs/results/cylinder-v2-training/scores.json.

With --plots DIR, per policy and warm-up: C_P and xi over the episode against those two baselines
(<run>__<steps>__xi0-<xi0>.png), and the vorticity at the episode's end beside the uncontrolled wake's, where the
open-loop study drew it (..._vorticity.png).

    python -m studies.cylinder_checkpoints docs/results/unfinished/cylinder__semantic__0__*/ [--xi0 0 6] [--all]
        [--embedder URL] [--record docs/results/cylinder-v2-training/scores.json --history history.png]
"""

from __future__ import annotations

import argparse
import fcntl
import json
import sys
from datetime import date
from pathlib import Path

import numpy as np
from linguafluid.sim.trace import RolloutTrace
from linguafluid.trainer.checkpoints import checkpoint_steps, run_checkpoints
from linguafluid.trainer.compare import UNLABELLED, env_kwargs, training
from linguafluid.trainer.config import load_config
from linguafluid.trainer.evaluate import semantic_rewards
from linguafluid.trainer.records import RunRecord
from linguafluid.trainer.reward import scorer_from_config

from studies.cylinder_open_loop import OUT as OPEN_LOOP_DIR
from studies.cylinder_open_loop import recorded_cases
from studies.drag_scores import score_policy

ROOT = Path(__file__).resolve().parents[1]
SOURCE = "python -m studies.cylinder_checkpoints --record"  # a ledger row scored here, not copied from a note
HISTORY_FLOOR = -60.0  # the history's return axis ends here: every v2 run from rest and most from xi0 = 6 sit above
UNCONTROLLED = OPEN_LOOP_DIR / "vorticity"  # 0__xi0-<xi0>.png: xi = 0 throughout, where it was drawn


def checkpoints(run: Path, every: bool) -> list[Path]:
    """The run's checkpoints, oldest first (only the latest unless `every`); a finished run's model.zip."""
    if (run / "model.zip").exists() and not every:
        return [run / "model.zip"]
    found = run_checkpoints(run)
    if not found:
        raise SystemExit(f"{run}: no checkpoints/rl_model_<steps>_steps.zip")
    return found if every else found[-1:]


def open_loop_baselines(xi0: float) -> dict[str, dict]:
    """{"best constant": case, "best case": case} from the same warm-up, where measured; a case as the open-loop
    study wrote it (its "case", "return" and "C_P" over the episode)."""
    cases = recorded_cases(xi0)
    constants = [c for c in cases if ":" not in c["case"]]
    best = {}
    if constants:
        best["best constant"] = max(constants, key=lambda c: c["return"])
    if cases:
        best["best case"] = max(cases, key=lambda c: c["return"])
    return best


def policy_steps(run: Path, policy: Path) -> int:
    """Training steps behind a policy: a checkpoint's, or for model.zip the run's total (run.json)."""
    if policy.name == "model.zip":
        return RunRecord.read(run).timesteps
    return checkpoint_steps(policy)


def run_label(run: Path) -> str:
    """ "semantic (default), seed 1" and the like: the semantic reward's label (the run's record), and
    ", gSDE exploration" where the run explored with gSDE, and the env's make arguments where it took any
    (", xi0=[0, 12]"); for the history plot."""
    meta = RunRecord.read(run)
    config = run / "config.yaml"
    reward = meta.reward + (f" ({meta.reward_label or UNLABELLED})" if meta.reward == "semantic" else "")
    extras = [extra for extra in (training(config), env_kwargs(config)) if extra]
    return ", ".join([f"{reward}, seed {meta.seed}", *extras])


def record(ledger: Path, rows: list[dict]) -> None:
    """Merge rows into the ledger, keyed by (run, steps, xi0): a re-scored checkpoint replaces its old row. The
    ledger is locked while it is read and rewritten, so that two scorings running side by side both land."""
    ledger.parent.mkdir(parents=True, exist_ok=True)
    with ledger.open("a+") as file:
        fcntl.flock(file, fcntl.LOCK_EX)
        file.seek(0)
        text = file.read()
        kept = json.loads(text) if text.strip() else []
        keys = {(row["run"], row["steps"], row["xi0"]) for row in rows}
        merged = [row for row in kept if (row["run"], row["steps"], row["xi0"]) not in keys] + rows
        merged.sort(key=lambda row: (row["run"], row["xi0"], row["steps"]))
        file.seek(0)
        file.truncate()
        file.write(json.dumps(merged, indent=1) + "\n")


def clipped(points: list[tuple[int, float]], floor: float) -> tuple[list[float], list[tuple[int, float]]]:
    """The returns raised to the floor (where the panel's axis ends), and the points that were below it."""
    return [max(value, floor) for _, value in points], [(steps, value) for steps, value in points if value < floor]


def plot_history(ledger: Path, out: Path, floor: float = HISTORY_FLOOR) -> None:
    """The ledger's deterministic returns against training steps, a panel per warm-up and a line per run. A return
    below `floor` is drawn on the floor as a downward triangle labelled with its value, so that one collapsed episode
    (-123) does not squeeze every other line into a band."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = json.loads(ledger.read_text())
    warmups = sorted({row["xi0"] for row in rows})
    labels = {row["run"]: row["label"] for row in rows}
    colours = {run: f"C{i}" for i, run in enumerate(sorted(labels))}  # one colour per run in every panel
    baselines = {xi0: open_loop_baselines(xi0) for xi0 in warmups}  # read once: the lines and the axis' top
    figure, axes = plt.subplots(1, len(warmups), figsize=(6 * len(warmups), 6.5), squeeze=False, sharey=True)
    for axis, xi0 in zip(axes[0], warmups, strict=True):
        for run in sorted({row["run"] for row in rows if row["xi0"] == xi0}):
            points = sorted((row["steps"], row["return"]) for row in rows if row["run"] == run and row["xi0"] == xi0)
            label = f"{labels[run]} ({run.split('__')[-1]})"
            shown, below = clipped(points, floor)
            axis.plot([steps for steps, _ in points], shown, marker="o", color=colours[run], label=label)
            for steps, value in below:
                axis.plot(steps, floor, marker="v", markersize=10, color=colours[run])
                axis.annotate(
                    f"{value:.1f}",
                    (steps, floor),
                    textcoords="offset points",
                    xytext=(7, 0),
                    ha="left",
                    va="center",
                    fontsize=7,
                    color=colours[run],
                )
        for (name, case), style in zip(baselines[xi0].items(), ("--", ":"), strict=False):
            axis.axhline(case["return"], color="grey", ls=style, label=f"open loop, {name} (xi {case['case']})")
        axis.set_title(f"from the warm-up xi0 = {xi0:g} (a return below {floor:g}: on the floor, labelled)", fontsize=9)
        axis.set_xlabel("training steps")
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0, -0.13))  # below: the floor stays readable
    top = max(
        max(row["return"] for row in rows),
        *(case["return"] for cases in baselines.values() for case in cases.values()),
    )
    axes[0][0].set_ylim(floor - 3, top + 2)
    axes[0][0].set_ylabel("deterministic episode return (physical)")
    figure.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out, dpi=110)
    plt.close(figure)


def plot(trace: RolloutTrace, label: str, xi0: float, stem: Path) -> None:
    """C_P and xi over the episode against the open-loop baselines; the last vorticity beside the uncontrolled."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    steps = trace.steps
    figure, (cp_axis, xi_axis) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    cp = [info["C_P"] for info in trace.info]
    cp_axis.plot(steps, cp, label=f"{label}: {np.sum(trace.physical):.2f}", color="black")
    for name, case in open_loop_baselines(xi0).items():
        cp_axis.plot(steps[: len(case["C_P"])], case["C_P"], label=f"{name}, xi {case['case']}: {case['return']:.2f}")
    cp_axis.axhline(0.0, color="grey", lw=0.8)
    cp_axis.set_ylabel("C_P (drag > 0)")
    cp_axis.set_title(f"from the warm-up xi0 = {xi0:g} (legend: return)", fontsize=9)
    cp_axis.legend(fontsize=8)
    xi_axis.plot(steps, np.concatenate([np.ravel(a) for a in trace.action]), color="black")
    xi_axis.set_ylabel("xi (policy)")
    xi_axis.set_xlabel("control step (0.1 D/U)")
    for axis in (cp_axis, xi_axis):
        axis.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(stem.with_suffix(".png"), dpi=110)
    plt.close(figure)
    pictures = [("this policy", trace.final_frame)]
    uncontrolled = UNCONTROLLED / f"0__xi0-{xi0:g}.png"
    if uncontrolled.exists():
        pictures.insert(0, ("uncontrolled (xi = 0)", np.asarray(Image.open(uncontrolled).convert("RGB"))))
    figure, axes = plt.subplots(len(pictures), 1, figsize=(8, 2.6 * len(pictures)), squeeze=False)
    for axis, (title, image) in zip(axes[:, 0], pictures, strict=True):
        axis.imshow(image)
        axis.set_title(f"{title}, vorticity at the episode's end", fontsize=9)
        axis.axis("off")
    figure.tight_layout()
    figure.savefig(stem.parent / f"{stem.name}_vorticity.png", dpi=110)
    plt.close(figure)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument(
        "runs", nargs="*", type=Path, help="run folders with checkpoints/ and config.yaml (none: redraw --history)"
    )
    parser.add_argument("--xi0", nargs="+", type=float, default=[0.0, 6.0], help="warm-ups to start from")
    parser.add_argument("--all", action="store_true", help="every checkpoint, not only the latest")
    parser.add_argument("--out", type=Path, default=None, help="append the markdown table here")
    parser.add_argument("--plots", type=Path, default=None, help="draw each episode into this folder")
    parser.add_argument("--embedder", default=None, help="also score each episode's semantic return (embedder URL)")
    parser.add_argument("--record", type=Path, default=None, help="merge the scores into this JSON ledger")
    parser.add_argument("--history", type=Path, default=None, help="draw the ledger's returns over steps here")
    args = parser.parse_args()
    if args.history is not None and args.record is None:
        parser.error("--history draws the --record ledger: give both")
    if not args.runs and args.history is None:
        parser.error("give run folders to score, or --record and --history to redraw the ledger alone")
    semantic_column = "semantic return | " if args.embedder else ""
    header = (
        f"| run | steps | xi0 | return | {semantic_column}late C_P | xi mean (min-max) | at a bound | "
        "open loop, same xi0 |"
    )
    lines = [header, "|---|---|---|---|---|---|---|---|" + ("---|" if args.embedder else "")]
    if args.runs:
        print(header)
    recorded = []
    for run in args.runs:
        config = load_config(run / "config.yaml")
        scorer = scorer_from_config(config.reward_spec(), config.embedder, url=args.embedder) if args.embedder else None
        label = run_label(run)
        for checkpoint in checkpoints(run, args.all):
            steps_run = policy_steps(run, checkpoint)
            steps = "final" if checkpoint.name == "model.zip" else f"{steps_run:,}"
            for xi0 in args.xi0:
                row, trace = score_policy(run, checkpoint, xi0)
                if args.plots is not None:
                    args.plots.mkdir(parents=True, exist_ok=True)
                    stem = args.plots / f"{run.name}__{steps.replace(',', '')}__xi0-{xi0:g}"
                    plot(trace, f"{steps} steps", xi0, stem)
                semantic = float(semantic_rewards(trace, scorer)[0].sum()) if scorer else None
                semantic_cell = f"{semantic:.2f} | " if scorer else ""
                where = {"run": run.name, "label": label, "steps": steps_run, "xi0": xi0}
                scored = {"semantic_return": semantic, "scored": date.today().isoformat(), "source": SOURCE}
                recorded.append(where | row | scored)
                cases = open_loop_baselines(xi0).items()
                baselines = "; ".join(f"{name} {case['case']}: {case['return']:.2f}" for name, case in cases)
                line = (
                    f"| {run.name} | {steps} | {xi0:g} | {row['return']:.2f} | {semantic_cell}{row['late_cp']:+.3f} | "
                    f"{row['xi_mean']:.1f} ({row['xi_min']:.1f}-{row['xi_max']:.1f}) | {row['at_bound']:.0%} | "
                    f"{baselines or 'not measured'} |"
                )
                lines.append(line)
                print(line, flush=True)
        if scorer is not None:
            scorer.service.close()
    if args.out is not None and args.runs:
        with args.out.open("a") as file:
            file.write("\n".join(lines) + "\n")
    if args.record is not None:
        record(args.record, recorded)
    if args.history is not None:
        plot_history(args.record, args.history)


if __name__ == "__main__":
    sys.exit(main())
