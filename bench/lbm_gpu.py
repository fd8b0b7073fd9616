"""LBM on a GPU (Simulation(backend="cuda")), side by side in one run, on the CylinderWake-v1 grid (768 x 288,
float32, the regularized collision), for the device machine: nothing but this repository, numpy, numba and
numba-cuda are needed.

(0) correctness on this device: the CUDA kernels against the numpy reference on a small wake (populations, forces);
(1) the device's copy bandwidth (device-to-device, 1 GiB), in GB/s, and the MLUPS it allows at 72 B per update;
(2) MLUPS of the full lattice step (edges, bulk, body nodes, forces, solids) for 1, 16 and 64 batched envs, and
    their share of that bound;
(3) cylinder env-steps/s: N CylinderWake-v1 envs in one CylinderWakeVectorEnv (one launch per pass for all).

Usage: python bench/lbm_gpu.py [--envs 1 16 64] [--steps 200] [--out FILE]   (figures also in bench/results/)
Targets (issue 17): >= 50% of the copy bound at 64 envs; >= 1,000 cylinder env-steps/s.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # a bare checkout: no install needed
from _results import save_results

BYTES_PER_UPDATE = 72


def import_linguafluid() -> None:
    """Make `linguafluid` importable from a bare checkout (services/ is the package, proto/ its proto)."""
    try:
        import linguafluid  # noqa: F401
    except ImportError:
        import importlib.util

        root = Path(__file__).resolve().parents[1]
        spec = importlib.util.spec_from_file_location(
            "linguafluid", root / "services" / "__init__.py", submodule_search_locations=[str(root / "services")]
        )
        module = importlib.util.module_from_spec(spec)
        sys.modules["linguafluid"] = module
        spec.loader.exec_module(module)


def copy_bandwidth(cuda, gigabytes: float = 1.0, repeats: int = 10) -> float:
    n = int(gigabytes * 2**30 // 4)
    source = cuda.to_device(np.ones(n, dtype=np.float32))
    target = cuda.device_array_like(source)
    target.copy_to_device(source)
    cuda.synchronize()
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        target.copy_to_device(source)
        cuda.synchronize()
        best = min(best, time.perf_counter() - start)
    return 2 * n * 4 / best / 1e9  # read + write


def parity() -> tuple[float, float]:
    from linguafluid.sim.physics.lbm import Simulation, flows

    geometry = flows.WakeGeometry(diameter=12, length=8, height=4, base_x=2, control_diameter=0.34)
    gpu = Simulation(geometry.flow(), geometry.tau, backend="cuda", collision="regularized")
    ref = Simulation(geometry.flow(), geometry.tau, backend="numpy", collision="regularized")
    for _ in range(2):
        forces = [s.advance(50, spin=[[0.0, -0.004]], ramp_steps=20) for s in (gpu, ref)]
    inner = np.s_[:, :, 1:-1, 1:-1]
    return float(np.abs(gpu.g[inner] - ref.g[inner]).max()), float(np.abs(forces[0] - forces[1]).max())


def lattice_mlups(geometry, n_envs: int, steps: int) -> float:
    from linguafluid.sim.physics.lbm import Simulation

    sim = Simulation(geometry.flow(), geometry.tau, n_envs=n_envs, backend="cuda", collision=geometry.collision)
    spin = np.zeros((n_envs, 2))
    spin[:, 1] = -0.01
    sim.advance(10, spin=spin, ramp_steps=5)  # compiles the kernels, uploads the state
    start = time.perf_counter()
    sim.advance(steps, spin=spin)  # returns the forces: the host waits for the last launch
    elapsed = time.perf_counter() - start
    cells = geometry.shape[0] * geometry.shape[1]
    return n_envs * steps * cells / elapsed / 1e6


def env_steps_per_second(n_envs: int, control_steps: int) -> tuple[float, float]:
    from linguafluid.sim.envs.cylinder import CylinderWakeVectorEnv

    envs = CylinderWakeVectorEnv(n_envs, geometry="v1", backend="cuda")
    start = time.perf_counter()
    envs.reset()
    reset_s = time.perf_counter() - start
    rng = np.random.default_rng(0)
    envs.step(rng.uniform(-4, 6, (n_envs, 1)))
    start = time.perf_counter()
    for _ in range(control_steps):
        envs.step(rng.uniform(-4, 6, (n_envs, 1)))
    return n_envs * control_steps / (time.perf_counter() - start), reset_s


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", type=int, nargs="+", default=[1, 16, 64])
    parser.add_argument("--steps", type=int, default=200, help="lattice steps timed per batch size")
    parser.add_argument("--env-batch", type=int, default=64, help="cylinder envs stepped together")
    parser.add_argument("--control-steps", type=int, default=10)
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "lbm_gpu.json")
    args = parser.parse_args()
    os.environ.setdefault("LF_LBM_CACHE_DIR", tempfile.mkdtemp(prefix="lf-lbm-gpu-"))
    import_linguafluid()
    from linguafluid.sim.tasks.cylinder import geometry
    from numba import cuda

    if os.environ.get("NUMBA_ENABLE_CUDASIM") == "1":
        name = "numba's CUDA simulator (correctness only: its timings mean nothing)"
    else:
        device = cuda.get_current_device()
        name = device.name.decode() if isinstance(device.name, bytes) else str(device.name)
        name += f" (compute capability {'.'.join(map(str, device.compute_capability))})"
    print(f"device: {name}", flush=True)
    record: dict = {"device": name}
    # the figures of every part that finished are saved, also when a later part fails
    try:
        record["parity_population_error"], record["parity_force_error"] = parity()
        print(
            f"parity with the numpy reference: populations {record['parity_population_error']:.1e}, "
            f"forces {record['parity_force_error']:.1e}",
            flush=True,
        )
        bandwidth = copy_bandwidth(cuda)
        bound = bandwidth * 1e9 / BYTES_PER_UPDATE / 1e6
        record.update(copy_gb_s=bandwidth, bound_mlups=bound)
        print(f"copy bandwidth (device to device): {bandwidth:.0f} GB/s -> bound {bound:,.0f} MLUPS", flush=True)
        geometry = geometry("v1")
        record["grid"] = list(geometry.shape)
        record["mlups"], record["share_of_bound"] = {}, {}
        for n in args.envs:
            value = lattice_mlups(geometry, n, args.steps)
            record["mlups"][str(n)], record["share_of_bound"][str(n)] = value, value / bound
            print(f"{n:3d} envs: {value:9,.0f} MLUPS ({value / bound:.0%} of the copy bound)", flush=True)
            save_results(args.out, **record)
        rate, reset_s = env_steps_per_second(args.env_batch, args.control_steps)
        record.update(env_batch=args.env_batch, env_steps_per_s=rate, reset_s=reset_s)
        print(f"cylinder: {rate:,.0f} env-steps/s, {args.env_batch} envs batched (resets: {reset_s:.1f} s)")
    finally:
        save_results(args.out, **record)


if __name__ == "__main__":
    main()
