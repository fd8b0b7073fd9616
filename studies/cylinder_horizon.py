"""Does the zero-power point come within reach over a longer horizon, and is C_P there independent of the lattice
Mach number? Constant-xi episodes at CylinderWake-v1's placement (beside the curved upstream surface, regularized
collision, D = 48, Re 500), from the cached uncontrolled warm-up (tU/D = 2.1), for a long control window, at two
lattice inflow velocities U (the same flow at half the Mach number costs twice the lattice steps).

For each (U, xi): C_P after every control step (0.05 D/U), its quarter means, the mean over the last `--tail`
steps, the control cylinder's surface Mach number (xi U / 2 * sqrt(3)), where it diverged if it did, and the wall
time per control step. Writes docs/results/cylinder-horizon/{results.json, table.md, cp_over_time.png}.

    python -m studies.cylinder_horizon                                   # U 0.04 and 0.02, xi 0 6 10 14 18, 240 steps
    python -m studies.cylinder_horizon --inflows 0.04 --xis 12 --steps 240 --processes 1
"""

from __future__ import annotations

import argparse
import json
import math
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np

from bench._results import save_results

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "results" / "cylinder-horizon"


def run_case(inflow: float, xi: float, steps: int) -> dict:
    from linguafluid.sim.envs.cylinder import CylinderWakeEnv
    from linguafluid.sim.envs.wake_batch import CONTROL_INTERVAL, WARMUP_END
    from linguafluid.sim.tasks.cylinder import geometry as registered_geometry

    geometry = replace(registered_geometry("v1"), inflow=inflow)
    env = CylinderWakeEnv(geometry=geometry, xi_range=(-4.0, max(20.0, xi)), control_steps=steps)
    env.reset()
    series: list[float] = []
    diverged_at = None
    started = time.perf_counter()
    for _ in range(steps):
        try:
            info = env.step(np.array([xi], dtype=np.float32))[4]
        except FloatingPointError:
            diverged_at = WARMUP_END + CONTROL_INTERVAL * (len(series) + 1)
            break
        series.append(info["C_P"])
    seconds = time.perf_counter() - started
    quarters = [float(np.mean(q)) for q in np.array_split(np.array(series), 4)] if len(series) >= 4 else []
    result = {
        "inflow": inflow,
        "xi": xi,
        "steps": steps,
        "tau": geometry.tau,
        "surface_mach": xi * inflow / 2 * math.sqrt(3),
        "end_time": WARMUP_END + CONTROL_INTERVAL * steps,
        "diverged_at": diverged_at,
        "C_P": series,
        "quarters": quarters,
        "seconds_per_step": seconds / max(len(series), 1),
    }
    quartered = "quarters " + " ".join(f"{q:.3f}" for q in quarters)
    status = f"diverged at tU/D {diverged_at:.2f}" if diverged_at else quartered
    print(f"U {inflow:.3f} xi {xi:5.1f}: {status} ({result['seconds_per_step']:.3f} s/step)", flush=True)
    return result


def tail_mean(result: dict, tail: int) -> float | None:
    return None if result["diverged_at"] else float(np.mean(result["C_P"][-tail:]))


def table(results: list[dict], tail: int) -> str:
    inflows = sorted({r["inflow"] for r in results}, reverse=True)
    xis = sorted({r["xi"] for r in results})
    by = {(r["inflow"], r["xi"]): r for r in results}
    lines = [
        f"| xi | surface Mach at U = {' / '.join(f'{u:g}' for u in inflows)} | "
        + " | ".join(f"U = {u:g}: quarter means of C_P | last {tail} steps" for u in inflows)
        + (" | difference" if len(inflows) == 2 else "")
        + " |",
        "|---|---|" + "---|---|" * len(inflows) + ("---|" if len(inflows) == 2 else ""),
    ]
    for xi in xis:
        cells, tails = [], []
        for u in inflows:
            r = by.get((u, xi))
            if r is None:
                cells += ["-", "-"]
                tails.append(None)
            elif r["diverged_at"]:
                cells += [f"diverged at tU/D {r['diverged_at']:.2f}", "-"]
                tails.append(None)
            else:
                tails.append(tail_mean(r, tail))
                cells += [" / ".join(f"{q:.2f}" for q in r["quarters"]), f"{tails[-1]:.3f}"]
        difference = ""
        if len(inflows) == 2:
            a, b = tails
            difference = " | -" if a is None or b is None else f" | {abs(a - b):.3f}"
        machs = " / ".join(f"{xi * u / 2 * math.sqrt(3):.2f}" for u in inflows)
        lines.append(f"| {xi:g} | {machs} | " + " | ".join(cells) + difference + " |")
    return "\n".join(lines)


def figure(results: list[dict]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    inflows = sorted({r["inflow"] for r in results}, reverse=True)
    columns = min(len(inflows), 2)
    rows = math.ceil(len(inflows) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(6.5 * columns, 3.8 * rows), squeeze=False, sharey=True)
    for axis in axes.flat[len(inflows) :]:
        axis.axis("off")
    for axis, u in zip(axes.flat, inflows, strict=False):
        for r in sorted((r for r in results if r["inflow"] == u), key=lambda r: r["xi"]):
            if r["diverged_at"]:  # its last steps blow up: shown in the table, not drawn
                continue
            t = 2.1 + 0.05 * np.arange(1, len(r["C_P"]) + 1)
            axis.plot(t, r["C_P"], label=f"xi = {r['xi']:g}", lw=1)
        axis.axhline(0, color="grey", lw=0.8)
        axis.set_title(f"lattice inflow U = {u:g}", fontsize=9)
        axis.set_xlabel("tU/D")
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7)
    for row in axes:
        row[0].set_ylabel("C_P (whole configuration)")
    axes[0][0].set_ylim(-0.6, 2.8)
    fig.tight_layout()
    OUT.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT / "cp_over_time.png", dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--inflows", default="0.04,0.02", help="lattice inflow velocities U")
    parser.add_argument("--xis", default="0,6,10,14,18", help="constant rotation rates")
    parser.add_argument("--steps", type=int, default=240, help="control steps of 0.05 D/U (240: to tU/D = 14.1)")
    parser.add_argument("--tail", type=int, default=40, help="steps averaged at the end")
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--fresh", action="store_true", help="forget earlier cases (default: merge into them)")
    args = parser.parse_args()
    cases = [(float(u), float(xi)) for u in args.inflows.split(",") for xi in args.xis.split(",")]
    with ProcessPoolExecutor(args.processes) as pool:
        futures = [pool.submit(run_case, u, xi, args.steps) for u, xi in cases]
        fresh = [f.result() for f in futures]
    earlier = (
        []
        if args.fresh or not (OUT / "results.json").exists()
        else json.loads((OUT / "results.json").read_text())["cases"]
    )
    cases_run = {(r["inflow"], r["xi"]) for r in fresh}
    results = sorted(
        [r for r in earlier if (r["inflow"], r["xi"]) not in cases_run] + fresh, key=lambda r: (-r["inflow"], r["xi"])
    )
    OUT.mkdir(parents=True, exist_ok=True)
    save_results(OUT / "results.json", tail=args.tail, cases=results)
    (OUT / "table.md").write_text(table(results, args.tail) + "\n")
    figure(results)
    print(table(results, args.tail))


if __name__ == "__main__":
    main()
