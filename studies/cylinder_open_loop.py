"""What open-loop control can do on `LinguaFluid/CylinderWake-v2`: the return and the late C_P of constant actions
and of two-phase schedules (one xi for the first k control steps, another after), from the warm-ups xi0 = 0 and 6.

These are the baselines a trained policy is judged against: the best constant action, and whether a policy that
changes its action over the episode (closed loop, or a schedule) beats every constant. Each case is one episode of
the registered env (120 control steps of 0.1 D/U, reward -|C_P|). Writes docs/results/cylinder-v2-open-loop/
{results.json, table.md, cp_over_time.png}, and the last vorticity picture of each case in vorticity/
(`--vorticity-only` runs cases for those alone, and draws vorticity.png from them).

    python -m studies.cylinder_open_loop                          # the default cases, 2 processes
    python -m studies.cylinder_open_loop --cases 22 10:20,22 --xi0 0 --processes 1

A case is "xi" (constant) or "xi1:k,xi2" (xi1 for the first k control steps, then xi2).
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from bench._results import save_results

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "results" / "cylinder-v2-open-loop"
RESULTS = OUT / "results.json"
ENV_ID = "LinguaFluid/CylinderWake-v2"
TAIL = 10  # the "late C_P": the mean over the last 10 control steps
DEFAULT_CASES = ("14", "16", "18", "20", "22", "24", "10:20,22", "10:40,22", "24:40,20", "14:30,20")


def schedule(case: str) -> tuple[float, int, float]:
    """A case as (xi1, k, xi2): "22" is (22, 0, 22), "10:20,22" is (10, 20, 22), xi1 for the first k steps."""
    try:
        if ":" not in case:
            return float(case), 0, float(case)
        first, rest = case.split(":")
        steps, second = rest.split(",")
        return float(first), int(steps), float(second)
    except ValueError:
        raise SystemExit(f"a case is 'xi' or 'xi1:k,xi2', not {case!r}") from None


def recorded_cases(xi0: float) -> list[dict]:
    """The cases this study recorded from warm-up xi0 (each with its "case", "return", "late_C_P" and "C_P" per
    control step), read from results.json; none where the study has not run."""
    if not RESULTS.exists():
        return []
    return [case for case in json.loads(RESULTS.read_text())["cases"] if float(case["xi0"]) == xi0]


def picture_name(case: str, xi0: float) -> str:
    return f"{case.replace(':', '-for-').replace(',', '-then-')}__xi0-{xi0:g}.png"


def run_case(case: str, xi0: float) -> dict:
    """One episode; its last vorticity picture goes to OUT/vorticity/."""
    import gymnasium as gym
    import linguafluid  # noqa: F401  (importing it registers the ids)
    from PIL import Image

    first, switch, second = schedule(case)
    env = gym.make(ENV_ID, xi0=xi0)
    env.reset(seed=0)
    series: list[float] = []
    started = time.perf_counter()
    truncated = False
    while not truncated:
        xi = first if len(series) < switch else second
        _, _, _, truncated, info = env.step(np.array([xi], dtype=np.float32))
        series.append(info["C_P"])
    seconds = time.perf_counter() - started
    (OUT / "vorticity").mkdir(parents=True, exist_ok=True)
    Image.fromarray(env.unwrapped.image()).save(OUT / "vorticity" / picture_name(case, xi0))
    env.close()
    return {
        "case": case,
        "xi0": xi0,
        "return": -float(np.abs(series).sum()),
        "late_C_P": float(np.mean(series[-TAIL:])),
        "C_P": series,
        "seconds_per_step": seconds / len(series),
    }


def table(results: list[dict]) -> str:
    lines = [
        "| case | xi0 | return | late C_P (last 10 steps) | mean C_P, steps 1-40 | 41-80 | 81-120 |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in sorted(results, key=lambda r: (r["xi0"], -r["return"])):
        thirds = " | ".join(f"{np.mean(part):.3f}" for part in np.array_split(np.array(r["C_P"]), 3))
        lines.append(f"| {r['case']} | {r['xi0']:g} | {r['return']:.2f} | {r['late_C_P']:.3f} | {thirds} |")
    return "\n".join(lines)


def figure(results: list[dict]) -> None:
    """C_P over the episode, one panel per warm-up: the constants, and the schedules dashed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    starts = sorted({r["xi0"] for r in results})
    fig, axes = plt.subplots(1, len(starts), figsize=(6.5 * len(starts), 3.8), squeeze=False, sharey=True)
    for axis, xi0 in zip(axes[0], starts, strict=True):
        for r in sorted((r for r in results if r["xi0"] == xi0), key=lambda r: r["return"], reverse=True):
            t = 2.1 + 0.1 * np.arange(1, len(r["C_P"]) + 1)  # tU/D at the end of each control step
            axis.plot(t, r["C_P"], "--" if ":" in r["case"] else "-", lw=1, label=f"{r['case']} ({r['return']:.2f})")
        axis.axhline(0, color="grey", lw=0.8)
        axis.set_title(f"{ENV_ID}, from the warm-up at xi0 = {xi0:g}", fontsize=9)
        axis.set_xlabel("tU/D")
        axis.grid(alpha=0.3)
        axis.legend(fontsize=6, title="case (return)", title_fontsize=7)
    axes[0][0].set_ylabel("C_P (whole configuration)")
    axes[0][0].set_ylim(-0.3, 1.2)
    fig.tight_layout()
    fig.savefig(OUT / "cp_over_time.png", dpi=110)
    plt.close(fig)


def vorticity_figure(pairs: list[tuple[str, float]]) -> None:
    """The last vorticity picture of each (case, xi0), one above the other (from OUT/vorticity/)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    fig, axes = plt.subplots(len(pairs), 1, figsize=(9, 3.6 * len(pairs)), squeeze=False)
    for axis, (case, xi0) in zip(axes[:, 0], pairs, strict=True):
        axis.imshow(np.asarray(Image.open(OUT / "vorticity" / picture_name(case, xi0))))
        label = f"constant xi = {case}" if ":" not in case else f"schedule {case}"
        axis.set_title(f"{ENV_ID} at tU/D 14.1, {label}, from xi0 = {xi0:g} (vorticity, +-10 U/D)", fontsize=9)
        axis.axis("off")
    fig.tight_layout()
    fig.savefig(OUT / "vorticity.png", dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cases", nargs="+", default=list(DEFAULT_CASES))
    parser.add_argument("--xi0", nargs="+", type=float, default=[0.0])
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--figure-only", action="store_true", help="redraw the figure from results.json")
    parser.add_argument(
        "--vorticity-only", action="store_true", help="run the cases for their last vorticity pictures only"
    )
    args = parser.parse_args()
    if args.figure_only:
        figure(json.loads(RESULTS.read_text())["cases"])
        return
    for case in args.cases:
        schedule(case)  # a malformed case fails before any episode runs
    jobs = [(case, xi0) for xi0 in args.xi0 for case in args.cases]
    results = []
    with ProcessPoolExecutor(args.processes) as pool:
        for result in pool.map(run_case, *zip(*jobs, strict=True)):
            print(
                f"{result['case']:>10} from xi0 = {result['xi0']:g}: return {result['return']:.2f}, "
                f"late C_P {result['late_C_P']:.3f} ({result['seconds_per_step']:.2f} s per step)",
                flush=True,
            )
            results.append(result)
    if args.vorticity_only:
        vorticity_figure(jobs)
        return
    OUT.mkdir(parents=True, exist_ok=True)
    save_results(RESULTS, env=ENV_ID, tail=TAIL, cases=results)
    (OUT / "table.md").write_text(table(results) + "\n")
    figure(results)
    print(table(results))


if __name__ == "__main__":
    main()
