"""Why `controlgym/<Name>-v0` defaults to smaller sizes than controlgym's (`DEFAULT_SIZES`): for each PDE env, the
mean-square field over 60 control steps (or the episode, if shorter) under zero and under seeded random actions,
at controlgym's own sizes and at ours, from the same seeded initial state; the largest relative difference and the
cost of a step at each (one BLAS thread). Writes docs/results/controlgym-sizes/table.md.

    python -m studies.controlgym_sizes [--ids Burgers,KuramotoSivashinsky] [--steps 60]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "results" / "controlgym-sizes"


def energy_trajectory(pde_id: str, sizes: dict, actions: np.ndarray) -> tuple[np.ndarray, float]:
    """controlgym's own class at `sizes`: the mean-square state after each step, and the seconds a step took."""
    from linguafluid.sim.envs.controlgym_pde import import_controlgym

    env = import_controlgym().make(pde_id, **sizes)
    env.reset(seed=3)
    energies = [float(np.mean(env.state**2))]
    started = time.perf_counter()
    with np.errstate(all="ignore"):
        for action in actions[: env.n_steps]:
            env.step(action)
            energies.append(float(np.mean(env.state**2)))
            if not np.isfinite(energies[-1]):
                break
    return np.array(energies), (time.perf_counter() - started) / (len(energies) - 1)


def main() -> None:
    from linguafluid.sim.envs.controlgym_pde import DEFAULT_SIZES, PDE_ENVS, limit_blas_threads

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ids", default=",".join(PDE_ENVS))
    parser.add_argument("--steps", type=int, default=60)
    args = parser.parse_args()
    limit_blas_threads()
    rows = [
        "| id | our sizes | policy | steps | max relative energy difference | ms a step (controlgym's / ours) |",
        "|---|---|---|---|---|---|",
    ]
    for name in args.ids.split(","):
        for policy in ("zero", "random"):
            rng = np.random.default_rng(0)
            actions = np.zeros((args.steps, 8)) if policy == "zero" else rng.uniform(-1, 1, (args.steps, 8))
            theirs, their_step = energy_trajectory(PDE_ENVS[name], {}, actions)
            ours, our_step = energy_trajectory(PDE_ENVS[name], DEFAULT_SIZES[name], actions)
            n = min(len(theirs), len(ours))
            difference = np.max(np.abs(ours[:n] - theirs[:n])) / max(np.max(np.abs(theirs[:n])), 1e-12)
            sizes = ", ".join(f"{k} {v}" for k, v in DEFAULT_SIZES[name].items())
            rows.append(
                f"| controlgym/{name}-v0 | {sizes} | {policy} | {n - 1} | {difference:.2%} | "
                f"{their_step * 1e3:.1f} / {our_step * 1e3:.1f} |"
            )
            print(rows[-1], flush=True)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "table.md").write_text("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
