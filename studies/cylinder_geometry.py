"""Where does a small rotating cylinder have authority over a semi-cylinder's drag? A geometry study at the
paper's set-up (semi-cylinder D = 48, Re 500, control from tU/D = 2.1 to 3.6 in 30 steps).

For each candidate configuration:
- constant-xi sweep over the action range: the mean C_P (and each body's share) over the last 10 control steps,
  from the uncontrolled warm-up (xi0 = 0); a run that diverges is recorded with the time it did;
- stability under random actions: episodes with xi drawn uniformly from [-4, 6] at every control step.
Prints a table, writes the results (results.json, merged into earlier ones by name), the table and figures under
docs/results/cylinder-geometry/ (C_P against xi per candidate; vorticity at the end of the uncontrolled and the
best constant-xi episodes).

    python -m studies.cylinder_geometry                   # every candidate, 2 processes
    python -m studies.cylinder_geometry --only v0,wake-axis --random 3
"""

from __future__ import annotations

import argparse
import json
import math
import os
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from bench._results import save_results

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "results" / "cylinder-geometry"
XIS = (-4.0, -2.0, 0.0, 2.0, 4.0, 6.0)
TAIL = 10  # control steps averaged at the end of an episode


@dataclass(frozen=True)
class Candidate:
    name: str
    description: str
    curved_side: str = "upstream"
    control_at: tuple[float, float] | None = None  # centre from the body's centre (mid flat face), in D
    control_diameter: float = 0.25
    collision: str = "trt"

    @property
    def label(self) -> str:
        return self.name if self.collision == "trt" else f"{self.name} ({self.collision})"

    def geometry(self):  # -> WakeGeometry (imported in the worker: numba compiles there)
        from linguafluid.sim.physics.lbm.flows import WakeGeometry

        return WakeGeometry(
            control_at=self.control_at,
            curved_side=self.curved_side,
            control_diameter=self.control_diameter,
            collision=self.collision,
        )


def _around(corner: tuple[float, float], distance: float, degrees: float) -> tuple[float, float]:
    angle = math.radians(degrees)
    return (round(corner[0] + distance * math.cos(angle), 4), round(corner[1] + distance * math.sin(angle), 4))


R, GAP, SMALL = 0.5, 1 / 16, 0.125  # body radius, default gap, control radius (d = D/4), all in D
CANDIDATES = [
    Candidate("v0", "CylinderWake-v0: behind the flat base, top flush with the upper shoulder"),
    Candidate("wake-axis", "behind the base on the wake axis", control_at=(GAP + SMALL, 0.0)),
    Candidate("base-shoulder", "behind the base, centred at the shoulder's height", control_at=(GAP + SMALL, R)),
    Candidate(
        "shoulder-45",
        "just outside the upper shoulder corner, 45 deg downstream-up, in the separating shear layer",
        control_at=_around((0.0, R), GAP + SMALL, 45),
    ),
    Candidate(
        "shoulder-90",
        "on top of the upper shoulder corner (above the separation point)",
        control_at=_around((0.0, R), GAP + SMALL, 90),
    ),
    Candidate(
        "shoulder-45-gap32",
        "shoulder-45 with the gap halved to D/32",
        control_at=_around((0.0, R), 1 / 32 + SMALL, 45),
    ),
    Candidate(
        "shoulder-45-d38",
        "shoulder-45 with d = 3D/8 (18 cells)",
        control_at=_around((0.0, R), GAP + 0.1875, 45),
        control_diameter=0.375,
    ),
    Candidate(
        "surface-120",
        "beside the curved upstream surface, 120 deg from the rear axis (60 deg from the front stagnation point)",
        control_at=_around((0.0, 0.0), R + GAP + SMALL, 120),
    ),
    *(
        Candidate(
            f"surface-{angle}",
            f"beside the curved upstream surface, {angle} deg from the rear axis"
            f" ({180 - angle} deg from the front stagnation point)",
            control_at=_around((0.0, 0.0), R + GAP + SMALL, angle),
        )
        for angle in (105, 135, 150)
    ),
    Candidate(
        "surface-120-gap32",
        "surface-120 with the gap halved to D/32",
        control_at=_around((0.0, 0.0), R + 1 / 32 + SMALL, 120),
    ),
    Candidate(
        "surface-120-d6",
        "surface-120 with d = D/6 (8 cells)",
        control_at=_around((0.0, 0.0), R + GAP + 1 / 12, 120),
        control_diameter=1 / 6,
    ),
    Candidate(
        "flat-front-rear-60",
        "flat side upstream, on the curved rear at 60 deg from the rear axis (120 deg from the front), as Fan et al.",
        curved_side="downstream",
        control_at=_around((0.0, 0.0), R + GAP + SMALL, 60),
    ),
]


def episode(env, actions: list[float], xi0: float = 0.0) -> dict:
    """One episode at the given actions; C_P per step, or where it diverged."""
    env.reset(options={"xi0": xi0})
    infos = []
    for xi in actions:
        try:
            infos.append(env.step(np.array([xi], dtype=np.float32))[4])
        except FloatingPointError:
            return {"diverged_at": float(env.sim.time[0] / env.geometry.steps_per_time_unit), "infos": infos}
    return {"diverged_at": None, "infos": infos}


def vorticity_image(env) -> np.ndarray:
    env.render_mode = "rgb_array"
    image = env.render()
    env.render_mode = None
    return image


def study(candidate: Candidate, n_random: int, seed: int) -> dict:
    from linguafluid.sim.envs.cylinder import CONTROL_STEPS, XI_MAX, XI_MIN, CylinderWakeEnv

    started = time.perf_counter()
    env = CylinderWakeEnv(geometry=candidate.geometry())
    sweep, images = [], {}
    for xi in XIS:
        run = episode(env, [xi] * CONTROL_STEPS)
        row: dict = {"xi": xi, "diverged_at": run["diverged_at"]}
        if run["diverged_at"] is None:
            tail = run["infos"][-TAIL:]
            row.update({k: float(np.mean([i[k] for i in tail])) for k in ("C_P", "C_P_body", "C_P_control")})
            images[xi] = vorticity_image(env)
        sweep.append(row)
        status = f"C_P {row['C_P']:.3f}" if run["diverged_at"] is None else f"diverged at tU/D {run['diverged_at']:.2f}"
        print(f"  {candidate.label:32s} xi {xi:5.1f}: {status}", flush=True)
    rng = np.random.default_rng(seed)
    finished = 0
    for _ in range(n_random):
        run = episode(env, list(rng.uniform(XI_MIN, XI_MAX, CONTROL_STEPS)))
        finished += run["diverged_at"] is None
    print(f"  {candidate.label:32s} random actions: {finished}/{n_random} finished", flush=True)
    stable = [r for r in sweep if r["diverged_at"] is None]
    uncontrolled = next((r["C_P"] for r in sweep if r["xi"] == 0.0 and r["diverged_at"] is None), None)
    best = min(stable, key=lambda r: abs(r["C_P"])) if stable else None
    return {
        "name": candidate.label,
        "collision": candidate.collision,
        "description": candidate.description,
        "curved_side": candidate.curved_side,
        "control_at": candidate.control_at,
        "control_diameter": candidate.control_diameter,
        "sweep": sweep,
        "uncontrolled_C_P": uncontrolled,
        "best_xi": best["xi"] if best else None,
        "best_abs_C_P": abs(best["C_P"]) if best else None,
        # best |C_P| over the uncontrolled one: <= 0.5 is the bar, the paper's "close to zero" the aim
        "authority": abs(best["C_P"]) / abs(uncontrolled) if best and uncontrolled else None,
        "xi6_finishes": any(r["xi"] == 6.0 and r["diverged_at"] is None for r in sweep),
        "random_finished": finished,
        "random_episodes": n_random,
        "wall_s": time.perf_counter() - started,
        "_images": (images.get(0.0), images.get(best["xi"]) if best else None),
    }


def table(results: list[dict]) -> str:
    head = " | ".join(f"xi = {xi:g}" for xi in XIS)
    lines = [
        f"| candidate | {head} | best |C_P| / uncontrolled | random finished | xi = 6 finishes |",
        "|---|" + "---|" * len(XIS) + "---|---|---|",
    ]
    for r in results:
        cells = [
            f"{row['C_P']:.2f}" if row["diverged_at"] is None else f"diverged ({row['diverged_at']:.2f})"
            for row in r["sweep"]
        ]
        authority = "n/a" if r["authority"] is None else f"{r['authority']:.2f} (xi {r['best_xi']:g})"
        lines.append(
            f"| {r['name']} | {' | '.join(cells)} | {authority} |"
            f" {r['random_finished']}/{r['random_episodes']} | {'yes' if r['xi6_finishes'] else 'no'} |"
        )
    return "\n".join(lines)


SHOWN = ("v0", "shoulder-45 (regularized)", "surface-105 (regularized)")  # the vorticity figure's rows


def slug(name: str) -> str:
    return name.replace(" (", "-").replace(")", "")


def save_snapshots(result: dict) -> None:
    """The near wake at xi = 0 and at the best constant xi, side by side: one PNG per candidate."""
    import matplotlib.image

    images = [image[:, : image.shape[1] // 2] for image in result.pop("_images") if image is not None]
    if images:
        folder = FIGURES / "vorticity"
        folder.mkdir(parents=True, exist_ok=True)
        matplotlib.image.imsave(folder / f"{slug(result['name'])}.png", np.hstack(images))


def figures(results: list[dict]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image
    import matplotlib.pyplot as plt

    collisions = sorted({r["collision"] for r in results}, key=["trt", "regularized"].index)
    figure, axes = plt.subplots(1, len(collisions), figsize=(6 * len(collisions), 4.5), squeeze=False, sharey=True)
    for axis, collision in zip(axes[0], collisions, strict=True):
        for r in (r for r in results if r["collision"] == collision):
            points = [(row["xi"], row["C_P"]) for row in r["sweep"] if row["diverged_at"] is None]
            if points:
                axis.plot(*zip(*points, strict=True), marker="o", label=r["name"].split(" (")[0])
        axis.axhline(0, color="grey", lw=0.8)
        axis.set_title(f"{collision} collision (missing points: diverged)", fontsize=9)
        axis.set_xlabel("xi (constant over the control window)")
        axis.grid(alpha=0.3)
        axis.legend(fontsize=6, ncol=2)
    axes[0][0].set_ylabel("C_P, mean over the last 10 control steps")
    figure.tight_layout()
    figure.savefig(FIGURES / "cp_against_xi.png", dpi=110)
    plt.close(figure)
    shown = [r for r in results if r["name"] in SHOWN and (FIGURES / "vorticity" / f"{slug(r['name'])}.png").exists()]
    if shown:
        figure, axes = plt.subplots(len(shown), 1, figsize=(9, 2.2 * len(shown)), squeeze=False)
        for (axis,), r in zip(axes, shown, strict=True):
            axis.imshow(matplotlib.image.imread(FIGURES / "vorticity" / f"{slug(r['name'])}.png"))
            axis.set_title(f"{r['name']}: xi = 0 (left), best constant xi = {r['best_xi']:g} (right)", fontsize=8)
            axis.axis("off")
        figure.tight_layout()
        figure.savefig(FIGURES / "vorticity.png", dpi=100)
        plt.close(figure)


def merged(fresh: list[dict], path: Path) -> list[dict]:
    """Earlier results from `path` with the fresh ones replacing those of the same name, in the study's order."""
    by_name = {}
    if path.exists():
        by_name = {r["name"]: r for r in json.loads(path.read_text())["candidates"]}
    by_name.update({r["name"]: r for r in fresh})
    order = [replace(c, collision=k).label for k in ("trt", "regularized") for c in CANDIDATES]
    return sorted(by_name.values(), key=lambda r: order.index(r["name"]) if r["name"] in order else len(order))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", help="comma-separated candidate names (default: all)")
    parser.add_argument("--random", type=int, default=10, help="random-action episodes per candidate")
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--collision",
        default="trt,regularized",
        help="comma-separated collision operators to study each candidate with",
    )
    parser.add_argument("--fresh", action="store_true", help="forget earlier results (default: merge into them)")
    args = parser.parse_args()
    chosen = CANDIDATES
    if args.only:
        names = args.only.split(",")
        unknown = set(names) - {c.name for c in CANDIDATES}
        if unknown:
            parser.error(f"unknown candidates {sorted(unknown)}; known: {[c.name for c in CANDIDATES]}")
        chosen = [c for c in CANDIDATES if c.name in names]
    chosen = [replace(c, collision=collision) for collision in args.collision.split(",") for c in chosen]
    os.environ.setdefault("LF_LBM_CACHE_DIR", tempfile.mkdtemp(prefix="lf-cylinder-geometry-"))
    print(f"{len(chosen)} studies, xi in {XIS}, {args.random} random episodes each", flush=True)
    with ProcessPoolExecutor(args.processes) as pool:
        fresh = list(pool.map(study, chosen, [args.random] * len(chosen), [args.seed] * len(chosen)))
    FIGURES.mkdir(parents=True, exist_ok=True)
    for result in fresh:
        save_snapshots(result)
    path = FIGURES / "results.json"  # committed beside the figures: the study is re-checkable from the repo
    results = fresh if args.fresh else merged(fresh, path)
    figures(results)
    text = table(results)
    print(text)
    (FIGURES / "table.md").write_text(text + "\n")
    save_results(path, candidates=results)


if __name__ == "__main__":
    main()
