"""LBM speed, side by side in one run, on the CylinderWake-v0 grid (768 x 288 cells, float32):

(1) this machine's memory-bandwidth bound: a large (512 MB) array copy, single thread, in GB/s, and the MLUPS it
    allows at 72 bytes per D2Q9 cell update (9 float32 read + 9 written); also the copy at the grids' own size;
(2) MLUPS of our full env step (ghost edges, bulk, Bouzidi body nodes, forces, solid reset), one thread, and its
    share of the bound; the bulk pass alone for comparison, with TRT and with the regularized collision;
(3) MLUPS of the numpy reference of the same scheme;
(4) wall time of one training episode (reset from the cached warm-up + 30 control steps), of computing the
    warm-up once, and env-steps/s of two envs batched one per thread.

Usage: python bench/lbm.py [--episodes 3]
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
from _results import save_results

BYTES_PER_UPDATE = 72


def copy_bandwidth(megabytes: int = 512, repeats: int = 10) -> float:
    source = np.ones(megabytes * 2**20 // 4, dtype=np.float32)
    target = np.empty_like(source)
    np.copyto(target, source)  # fault the pages in
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        np.copyto(target, source)
        best = min(best, time.perf_counter() - start)
    return 2 * source.nbytes / best / 1e9  # read + write


def bulk_mlups_of(constants: list, src, dst, rates, cells: int, rounds: int = 7, passes: int = 30) -> list[float]:
    """MLUPS of the bulk pass for each constants vector: rounds interleaved, best round each, so that a burst of
    load on a shared machine hits every variant alike instead of one."""
    from linguafluid.sim.physics.lbm import kernels

    segments = (rates.seg_start, rates.seg_end, rates.seg_omega_p, rates.seg_omega_m, rates.seg_sigma)
    best = [0.0] * len(constants)
    for k in constants:
        kernels.stream_collide(src, dst, k, rates.sigma_y, *segments)  # compile
    for _ in range(rounds):
        for index, k in enumerate(constants):
            start = time.perf_counter()
            for _ in range(passes):
                kernels.stream_collide(src, dst, k, rates.sigma_y, *segments)
            best[index] = max(best[index], passes * cells / (time.perf_counter() - start) / 1e6)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=3)
    args = parser.parse_args()
    os.environ.setdefault("LF_LBM_CACHE_DIR", tempfile.mkdtemp(prefix="lf-lbm-bench-"))
    import numba
    from linguafluid.sim.envs.cylinder import CylinderWakeEnv, CylinderWakeVectorEnv
    from linguafluid.sim.physics.lbm import Simulation, kernels

    numba.set_num_threads(1)
    env = CylinderWakeEnv()
    cells = env.geometry.shape[0] * env.geometry.shape[1]
    start = time.perf_counter()
    env.reset()
    warmup_s = time.perf_counter() - start  # includes JIT compiles unless numba's cache is warm

    bandwidth = copy_bandwidth()
    bound = bandwidth * 1e9 / BYTES_PER_UPDATE / 1e6
    # the two grids one step streams between (16 MB) partly fit this CPU's last-level cache: the same copy at
    # that size shows how far the cache lifts the bound
    grid_bandwidth = copy_bandwidth(megabytes=max(1, 2 * env.sim.g[0].nbytes // 2**20), repeats=50)

    episodes = []
    for _ in range(args.episodes):
        start = time.perf_counter()
        env.reset()
        for step in range(30):
            env.step(np.array([6.0 if step % 2 else 0.0], dtype=np.float32))
        episodes.append(time.perf_counter() - start)
    episode_s = min(episodes)
    updates_per_episode = 30 * env.steps_per_control * cells
    env_mlups = updates_per_episode / episode_s / 1e6

    sim = env.sim
    src, dst = sim.g[0], np.empty_like(sim.g[0])
    rates = sim.scheme.kernel_rates

    trt_k, regularized_k = sim.scheme.k.copy(), sim.scheme.k.copy()
    trt_k[kernels.K_REGULARIZED], regularized_k[kernels.K_REGULARIZED] = 0.0, 1.0
    bulk_mlups, bulk_regularized_mlups = bulk_mlups_of([trt_k, regularized_k], src, dst, rates, cells)

    reference = Simulation(env.geometry.flow(), env.geometry.tau, backend="numpy")
    reference.advance(1)
    start = time.perf_counter()
    reference.advance(10)
    numpy_mlups = 10 * cells / (time.perf_counter() - start) / 1e6

    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    pair = CylinderWakeVectorEnv(2)
    pair.reset()
    actions = np.array([[3.0], [-2.0]], dtype=np.float32)
    pair.step(actions)
    start = time.perf_counter()
    for _ in range(10):
        pair.step(actions)
    batched_rate = 20 / (time.perf_counter() - start)
    single_rate = 30 / episode_s

    print(f"memory bandwidth (array copy, 1 thread): {bandwidth:.1f} GB/s -> bound {bound:.0f} MLUPS at 72 B/update")
    print(
        f"  the same copy at the size of the two grids: {grid_bandwidth:.1f} GB/s "
        f"-> {grid_bandwidth * 1e9 / BYTES_PER_UPDATE / 1e6:.0f} MLUPS"
    )
    print(f"full env step, 1 thread:   {env_mlups:7.1f} MLUPS  ({env_mlups / bound:.0%} of the bound)")
    print(f"bulk pass alone, 1 thread: {bulk_mlups:7.1f} MLUPS  ({bulk_mlups / bound:.0%} of the bound)")
    print(
        f"  with the regularized collision (CylinderWake-v1): {bulk_regularized_mlups:7.1f} MLUPS "
        f"({bulk_regularized_mlups / bulk_mlups:.2f}x TRT's)"
    )
    print(f"numpy reference:           {numpy_mlups:7.1f} MLUPS  (fused kernels {env_mlups / numpy_mlups:.0f}x faster)")
    print(f"episode (reset + 30 control steps): {episode_s:.2f} s; warm-up computed once: {warmup_s:.1f} s")
    print(
        f"env-steps/s: one env {single_rate:.1f}, two envs batched one per thread {batched_rate:.1f} "
        f"({batched_rate / single_rate:.2f}x)"
    )
    save_results(
        Path(__file__).parent / "results" / "lbm.json",
        grid=list(env.geometry.shape),
        bandwidth_gb_s=bandwidth,
        bound_mlups=bound,
        grid_size_copy_gb_s=grid_bandwidth,
        env_mlups=env_mlups,
        bulk_mlups=bulk_mlups,
        bulk_regularized_mlups=bulk_regularized_mlups,
        numpy_mlups=numpy_mlups,
        episode_s=episode_s,
        warmup_s=warmup_s,
        env_steps_per_s_single=single_rate,
        env_steps_per_s_batched_pair=batched_rate,
    )


if __name__ == "__main__":
    main()
