"""Full-size validation of the LBM solver and the cylinder env (minutes; the default tests run small versions).

- Schaefer & Turek (1996) 2D-1 (Re 20: C_D 5.57-5.59) and 2D-2 (Re 100: St 0.295-0.305, max C_D 3.22-3.24), each
  within 3%, at D = 20 and 40 cells;
- Poiseuille viscosity from the pressure gradient and a decaying shear wave, to 1%; mass in a closed box to 1e-6;
- Taylor-Couette between rotating cylinders: L2 error at R2 = 8, 16, 32, 64 and the observed order;
- stability of the cylinder env: at each tau from 0.505 to 0.53 (Re = U D / nu with U = 0.04), whether warm-up plus
  an episode of bang-bang control between the action bounds stays finite; and random-action episodes at Re 500;
- C_P against a constant xi over the action range (plot: bench/results/cylinder_xi_sweep.png).

Usage: python bench/lbm_validation.py [--quick]   (--quick: D = 20 only, fewer sweep points)
"""

from __future__ import annotations

import argparse
import itertools
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import save_results

RESULTS = Path(__file__).parent / "results"


def check(label: str, value: float, low: float, high: float, tolerance: float) -> dict:
    """Within `tolerance` (relative) of the reference interval [low, high]?"""
    nearest = min(max(value, low), high)
    error = abs(value - nearest) / nearest
    ok = error <= tolerance
    print(f"  {label:<44} {value:9.4f}  ref {low:g}-{high:g}  off {error:6.2%}  {'ok' if ok else 'FAIL'}", flush=True)
    return {"value": float(value), "reference": [low, high], "relative_error": float(error), "ok": bool(ok)}


def schafer_turek(diameters: list[int]) -> dict:
    from linguafluid.sim.physics.lbm import validation

    out = {}
    for d in diameters:
        print(f"Schaefer-Turek, D = {d} cells", flush=True)
        start = time.perf_counter()
        steady = validation.schafer_turek_steady(diameter=d)
        unsteady = validation.schafer_turek_unsteady(diameter=d)
        out[f"D{d}"] = {
            "2D-1 C_D": check("2D-1 drag coefficient", steady.value, 5.57, 5.59, 0.03),
            "2D-2 St": check("2D-2 Strouhal number", unsteady.value, 0.295, 0.305, 0.03),
            "2D-2 max C_D": check("2D-2 maximum drag coefficient", unsteady.detail["max_drag"], 3.22, 3.24, 0.03),
            "seconds": time.perf_counter() - start,
        }
    return out


def analytic_cases() -> dict:
    from linguafluid.sim.physics.lbm import validation

    print("Analytic cases", flush=True)
    poiseuille = validation.poiseuille_viscosity(height=40)
    shear = validation.shear_wave_viscosity(n=64)
    mass = validation.closed_box_mass_drift(n=128, steps=20000)
    out = {
        "poiseuille nu ratio": check("Poiseuille: nu from dp/dx over nominal", poiseuille.value, 1, 1, 0.01),
        "shear wave nu ratio": check("shear wave: fitted nu over nominal", shear.value, 1, 1, 0.01),
        "closed box mass drift": float(mass.value),
    }
    print(
        f"  {'closed box (lid-driven, 20000 steps): mass drift':<44} {mass.value:9.2e}  limit 1e-6  "
        f"{'ok' if mass.value < 1e-6 else 'FAIL'}"
    )
    errors = []
    for radius in (8, 16, 32, 64):
        measured = validation.taylor_couette_error(radius)
        errors.append(measured.value)
        print(
            f"  Taylor-Couette R2 = {radius:3d}: L2 error {measured.value:.2e}, torque / analytic "
            f"{measured.detail['torque_ratio']:.4f}",
            flush=True,
        )
    orders = [float(np.log2(a / b)) for a, b in itertools.pairwise(errors)]
    print(f"  Taylor-Couette observed orders: {', '.join(f'{o:.2f}' for o in orders)}")
    out["taylor couette errors"] = errors
    out["taylor couette orders"] = orders
    return out


def stability(taus: list[float]) -> dict:
    from linguafluid.sim.envs.cylinder import XI_MAX, XI_MIN, CylinderWakeEnv
    from linguafluid.sim.physics.lbm.flows import WakeGeometry

    print("Stability of the cylinder env (warm-up + 30 bang-bang steps between the action bounds)", flush=True)
    out = {}
    for tau in taus:
        base = WakeGeometry()
        reynolds = base.inflow * base.diameter / ((tau - 0.5) / 3)
        env = CylinderWakeEnv(geometry=WakeGeometry(reynolds=reynolds))
        try:
            env.reset()
            for step in range(30):
                env.step(np.array([XI_MAX if step % 2 else XI_MIN], dtype=np.float32))
            stable = True
        except FloatingPointError:
            stable = False
        out[f"{tau:.4f}"] = {"reynolds": reynolds, "stable": stable}
        print(f"  tau {tau:.4f} (Re {reynolds:6.0f}): {'stable' if stable else 'DIVERGED'}", flush=True)
    env = CylinderWakeEnv()
    rng = np.random.default_rng(0)
    finished = 0
    for _ in range(10):
        env.reset()
        try:
            for _ in range(30):
                env.step(rng.uniform(XI_MIN, XI_MAX, 1).astype(np.float32))
            finished += 1
        except FloatingPointError:
            pass
    print(f"  Re 500, uniformly random xi: {finished}/10 episodes finished")
    out["random episodes finished of 10"] = finished
    return out


def xi_sweep(values: list[float]) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from linguafluid.sim.envs.cylinder import CylinderWakeEnv

    print("C_P against a constant xi (mean over the last 10 control steps)", flush=True)
    env = CylinderWakeEnv()
    rows = []
    for xi in values:
        env.reset()
        infos = [env.step(np.array([xi], dtype=np.float32))[4] for _ in range(30)]
        tail = infos[-10:]
        row = {
            key: float(np.mean([i[key] for i in tail])) for key in ("C_P", "C_P_body", "C_P_control", "control_power")
        }
        rows.append({"xi": xi, **row})
        print(
            f"  xi {xi:5.1f}: C_P {row['C_P']:6.3f} (body {row['C_P_body']:6.3f}, control {row['C_P_control']:6.3f}),"
            f" control power {row['control_power']:6.3f}",
            flush=True,
        )
    figure, axis = plt.subplots(figsize=(6, 4))
    xs = [r["xi"] for r in rows]
    for key, label in (
        ("C_P", "C_P, whole configuration"),
        ("C_P_body", "semi-cylinder"),
        ("C_P_control", "control cylinder"),
        ("control_power", "control power"),
    ):
        axis.plot(xs, [r[key] for r in rows], marker="o", label=label)
    axis.axhline(0, color="grey", lw=0.8)
    axis.set_xlabel("xi (constant over the episode)")
    axis.set_ylabel("coefficient, mean over tU/D 3.1-3.6")
    axis.legend(fontsize=8)
    axis.grid(alpha=0.3)
    figure.tight_layout()
    RESULTS.mkdir(parents=True, exist_ok=True)
    figure.savefig(RESULTS / "cylinder_xi_sweep.png", dpi=110)
    return {"rows": rows}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    os.environ.setdefault("LF_LBM_CACHE_DIR", tempfile.mkdtemp(prefix="lf-lbm-validation-"))
    record = {
        "schafer_turek": schafer_turek([20] if args.quick else [20, 40]),
        "analytic": analytic_cases(),
        "stability": stability(
            [0.505, 0.51, 0.5115, 0.52, 0.53]
            if args.quick
            else [0.505, 0.5075, 0.51, 0.5115, 0.5125, 0.515, 0.52, 0.53]
        ),
        "xi_sweep": xi_sweep(
            [-4.0, -2.0, 0.0, 2.0, 4.0, 6.0]
            if args.quick
            else [-4.0, -3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        ),
    }
    save_results(RESULTS / "lbm_validation.json", **record)


if __name__ == "__main__":
    main()
