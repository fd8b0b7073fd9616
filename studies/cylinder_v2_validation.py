"""The LBM validation at CylinderWake-v2's lattice settings: the regularized collision, D = 48 cells, lattice inflow
U = 0.01 (tau = 0.5029 at Re 500).

- shear-wave viscosity at v2's tau (fitted nu over the nominal; 1.0 is exact);
- Schaefer-Turek 2D-2 (Re 100) at v2's resolution and lattice velocity (D = 48, U_mean = 0.01: tau = 0.5144 there,
  since Re differs): the Strouhal number against the reference 0.295-0.305 and the maximum drag against 3.22-3.24.

Writes docs/results/cylinder-horizon/v2-validation.json.

    python -m studies.cylinder_v2_validation
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from bench._results import save_results

ROOT = Path(__file__).resolve().parents[1]
ST_REFERENCE = {"strouhal": (0.295, 0.305), "max_drag": (3.22, 3.24)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--diameter", type=int, default=48)
    parser.add_argument("--inflow", type=float, default=0.01)
    args = parser.parse_args()
    from linguafluid.sim.physics.lbm import validation
    from linguafluid.sim.tasks.cylinder import geometry

    tau = geometry("v2").tau
    record: dict = {"tau": tau}
    for collision in ("regularized", "trt"):
        started = time.perf_counter()
        shear = validation.shear_wave_viscosity(n=64, tau=tau, collision=collision)
        record[f"shear_wave_{collision}"] = {"nu_ratio": shear.value, **shear.detail}
        print(
            f"shear wave, {collision}, tau {tau:.5f}: nu measured / nominal = {shear.value:.4f} "
            f"({time.perf_counter() - started:.0f} s)",
            flush=True,
        )
    started = time.perf_counter()
    st = validation.schafer_turek_unsteady(diameter=args.diameter, u_mean=args.inflow, collision="regularized")
    low, high = ST_REFERENCE["strouhal"]
    error = 0.0 if low <= st.value <= high else min(abs(st.value - low) / low, abs(st.value - high) / high)
    drag = st.detail["max_drag"]
    dlow, dhigh = ST_REFERENCE["max_drag"]
    drag_error = 0.0 if dlow <= drag <= dhigh else min(abs(drag - dlow) / dlow, abs(drag - dhigh) / dhigh)
    record["schafer_turek_2d2"] = {
        "diameter": args.diameter,
        "u_mean": args.inflow,
        "strouhal": st.value,
        "strouhal_error": error,
        "max_drag_error": drag_error,
        **st.detail,
    }
    print(
        f"Schaefer-Turek 2D-2, D {args.diameter}, U {args.inflow}: St {st.value:.4f} ({error:.1%} outside "
        f"{low}-{high}), max C_D {drag:.3f} ({drag_error:.1%} outside {dlow}-{dhigh}), tau {st.detail['tau']:.4f} "
        f"({time.perf_counter() - started:.0f} s)",
        flush=True,
    )
    save_results(ROOT / "docs" / "results" / "cylinder-horizon" / "v2-validation.json", **record)


if __name__ == "__main__":
    main()
