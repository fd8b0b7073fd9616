"""The remote step against the wire's own cost, through one Zenoh router, side by side in one run:

- a bare Zenoh query/reply (a queryable in its own process that answers every query with a fixed 64-byte reply),
  asked through a pre-declared querier, as RemoteVecEnv asks;
- `RemoteVecEnv.step` on a pendulum worker with 1 env, and on one with 16 envs;
- the same with 1 env of Pendulum-v1 served as any Gymnasium id is (a derived task: `gym.make`'s env and its
  wrappers, stepped by SequentialVectorEnv), the cost of the generic path beside our batched pendulum.

Rounds alternate between the four, so a busy moment of this shared machine touches all of them alike. Prints the
p50 and p95 of each and the ratios to the bare query. Targets (issue "Fast"): 1 env <= 1.5x, 16 envs <= 2x.

    python bench/remote_step.py [--steps 2000] [--rounds 4]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import zenoh
from linguafluid.sim.transport import open_session
from linguafluid.trainer.remote import RemoteVecEnv

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _bus as bus
from _results import latency_ms, save_results

ECHO = textwrap.dedent(
    """
    import sys, threading
    from linguafluid.sim.transport import open_session
    session = open_session(connect=[sys.argv[1]], wait_s=30)
    reply = b"\\x00" * 64
    queryable = session.declare_queryable("bench/echo", lambda query: query.reply(query.key_expr, reply))
    print("ready", flush=True)
    threading.Event().wait()
    """
)


def bare_round_trips(session: zenoh.Session, steps: int) -> list[float]:
    querier = session.declare_querier("bench/echo", timeout=5.0, express=True)
    payload = b"\x00" * 32
    trips = []
    for _ in range(steps):
        tick = time.perf_counter()
        for reply in querier.get(payload=payload):
            reply.ok.payload.to_bytes()
            break
        trips.append(time.perf_counter() - tick)
    querier.undeclare()
    return trips


def step_round_trips(env: RemoteVecEnv, steps: int, rng: np.random.Generator) -> list[float]:
    actions = rng.uniform(-2, 2, (steps, env.num_envs, 1)).astype(np.float32)
    trips = []
    for i in range(steps):
        tick = time.perf_counter()
        env.step(actions[i])
        trips.append(time.perf_counter() - tick)
    return trips


def measure(steps: int, rounds: int) -> dict[str, list[float]]:
    """Round trips in seconds of each kind: "bare", "1 env", "16 envs", "1 env, generic" (router, echo and workers
    started here)."""
    with bus.router() as (router, processes):
        echo = bus.spawn("-c", ECHO, router, stdout=subprocess.PIPE)
        processes.append(echo)
        for envs in (1, 16):
            worker = ["--task", "pendulum", "--envs", str(envs), "--id", f"bench-{envs}", "--connect", router]
            processes.append(bus.spawn("-m", "linguafluid.sim", *worker, "--frame-fps", "0"))
        generic = ["--task", "gym-pendulum", "--env-id", "Pendulum-v1", "--id", "bench-g", "--connect", router]
        processes.append(bus.spawn("-m", "linguafluid.sim", *generic, "--frame-fps", "0"))
        assert echo.stdout is not None and echo.stdout.readline().strip() == b"ready"
        session = open_session(connect=[router], wait_s=30)
        envs: dict[int | str, RemoteVecEnv] = {
            n: RemoteVecEnv("pendulum", session=session, workers=[f"bench-{n}"]) for n in (1, 16)
        }
        envs["generic"] = RemoteVecEnv("gym-pendulum", session=session, workers=["bench-g"])
        rng = np.random.default_rng(0)
        for env in envs.values():
            env.reset()
            step_round_trips(env, 200, rng)  # warm up
        bare_round_trips(session, 200)
        trips: dict[str, list[float]] = {"bare": [], "1 env": [], "16 envs": [], "1 env, generic": []}
        for _ in range(rounds):
            trips["bare"] += bare_round_trips(session, steps)
            trips["1 env"] += step_round_trips(envs[1], steps, rng)
            trips["16 envs"] += step_round_trips(envs[16], steps, rng)
            trips["1 env, generic"] += step_round_trips(envs["generic"], steps, rng)
        for env in envs.values():
            env.close()
        session.close()
        return trips


def report(trips: dict[str, list[float]], steps: int, rounds: int) -> dict[str, float]:
    """Prints p50, p95 and the ratio to the bare query of each kind; returns them for the results file."""
    stats = {kind: latency_ms(values) for kind, values in trips.items()}
    bare = stats["bare"]["p50_ms"]
    print(f"through one router, {rounds} rounds x {steps} requests of each kind, alternating:")
    results: dict[str, float] = {}
    for kind, latency in stats.items():
        p50, p95 = latency["p50_ms"], latency["p95_ms"]
        ratio = p50 / bare
        target = {"1 env": " (target <= 1.5x)", "16 envs": " (target <= 2x)"}.get(kind, "")
        print(f"  {kind:>14}: p50 {p50:.3f} ms, p95 {p95:.3f} ms   {ratio:.2f}x the bare query{target}")
        key = kind.replace(", ", "_").replace(" ", "_")
        results |= {f"{key}_p50_ms": p50, f"{key}_p95_ms": p95, f"{key}_ratio": ratio}
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=2000, help="requests of each kind per round")
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--json", type=Path, default=Path("bench/results/remote_step.json"))
    args = parser.parse_args()
    save_results(args.json, **report(measure(args.steps, args.rounds), args.steps, args.rounds))


if __name__ == "__main__":
    main()
