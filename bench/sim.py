"""Pendulum, 16 envs: in-process DummyVecEnv vs RemoteVecEnv over Zenoh with 2 workers x 8 envs, side by side.

Prints env-steps/s for both and the round trip per vector step (p50/p99) of the remote one.
Targets: round trip p50 <= 0.5 ms; >= 10,000 env-steps/s remote.

Then, through one router, the remote step against the wire's own cost (`bench/remote_step.py`): a bare Zenoh
query/reply, `RemoteVecEnv.step` with 1 env and with 16 envs on one worker, and their ratios.

Usage: python bench/sim.py [--steps 3000] [--router-steps 1000 --router-rounds 3]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
from linguafluid.trainer.vecenvs.remote import RemoteVecEnv

sys.path.insert(0, str(Path(__file__).resolve().parent))
import remote_step
from _results import save_results
from linguafluid.local import free_port
from stable_baselines3.common.vec_env import DummyVecEnv


def drive(env, steps: int) -> tuple[float, list[float]]:
    rng = np.random.default_rng(0)
    actions = rng.uniform(-2, 2, (steps, env.num_envs, 1)).astype(np.float32)
    env.reset()
    for i in range(50):
        env.step(actions[i])
    round_trips = []
    start = time.perf_counter()
    for i in range(steps):
        tick = time.perf_counter()
        env.step(actions[i])
        round_trips.append(time.perf_counter() - tick)
    return steps * env.num_envs / (time.perf_counter() - start), round_trips


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=3000, help="vector steps per measurement")
    parser.add_argument("--json", type=Path, default=Path("bench/results/sim.json"))
    parser.add_argument("--router-steps", type=int, default=1000, help="requests of each kind per round, via router")
    parser.add_argument("--router-rounds", type=int, default=3)
    args = parser.parse_args()

    local = DummyVecEnv([lambda: gym.make("Pendulum-v1") for _ in range(16)])
    local_rate, local_trips = drive(local, args.steps)
    local.close()

    endpoints = [f"tcp/127.0.0.1:{free_port()}" for _ in range(2)]
    workers = [
        subprocess.Popen(
            [
                sys.executable,
                "-m",
                "linguafluid.sim",
                "--task",
                "pendulum",
                "--envs",
                "8",
                "--id",
                f"bench-{i}",
                "--listen",
                endpoint,
            ],
            stderr=subprocess.DEVNULL,
        )
        for i, endpoint in enumerate(endpoints)
    ]
    try:
        remote = RemoteVecEnv("pendulum", connect=endpoints, min_workers=2, discovery_timeout=60)
        remote_rate, remote_trips = drive(remote, args.steps)
        remote.close()
    finally:
        for worker in workers:
            worker.terminate()
            worker.wait(timeout=20)

    def quantiles(values: list[float]) -> tuple[float, float]:
        q = statistics.quantiles(values, n=100)
        return q[49] * 1000, q[98] * 1000

    local_p50, local_p99 = quantiles(local_trips)
    remote_p50, remote_p99 = quantiles(remote_trips)
    print(
        f"in-process DummyVecEnv, 16 envs:     {local_rate:9.0f} env-steps/s   vector step p50 {local_p50:.3f} ms, "
        f"p99 {local_p99:.3f} ms"
    )
    print(
        f"Zenoh, 2 workers x 8 envs:           {remote_rate:9.0f} env-steps/s   round trip p50 {remote_p50:.3f} ms, "
        f"p99 {remote_p99:.3f} ms   ({remote_rate / local_rate:.2f}x in-process)"
    )
    print("targets: remote >= 10,000 env-steps/s, round trip p50 <= 0.5 ms")
    through_router = remote_step.report(
        remote_step.measure(args.router_steps, args.router_rounds), args.router_steps, args.router_rounds
    )
    save_results(
        args.json,
        **through_router,
        local_env_steps_per_s=local_rate,
        remote_env_steps_per_s=remote_rate,
        local_step_p50_ms=local_p50,
        remote_round_trip_p50_ms=remote_p50,
        remote_round_trip_p99_ms=remote_p99,
    )


if __name__ == "__main__":
    main()
