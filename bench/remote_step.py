"""The remote step against the wire's own cost, through one router locked as `make run` locks it (credentials and
access control), side by side in one run:

- a bare Zenoh query/reply (a queryable in its own process that answers every query with a fixed 64-byte reply),
  asked through a pre-declared querier, as RemoteVecEnv asks;
- `RemoteVecEnv.step` on a pendulum worker with 1 env, and on one with 16 envs;
- the same with 1 env of Pendulum-v1 served as any Gymnasium id is (a derived task: `gym.make`'s env and its
  wrappers, stepped by SequentialVectorEnv), the cost of the generic path beside our batched pendulum.

With `--against REV`, the same for the code of revision REV (its router, credentials and access control, its
workers and its RemoteVecEnv: the whole bus as that revision locks it), old and new in alternating rounds. With
`--plain`, the same for this tree's code on another router, locked by the same kind of passwords and access control
over plain TCP instead of mutual TLS: what TLS costs. With `--guard`, the same on a router behind its guard
(HAProxy, `linguafluid router --guard`), and with `--local`, the same with the workers and the probe on the
router's local socket (`--local-socket`, as `make run` runs them): what each way in costs. Each round of each
variant is a probe process of its own (this file with `--probe`), so each imports its own revision. Prints the p50
and p95 of each kind, the ratios to the bare query, and new / old, TLS / plain and direct / guarded. Targets
(issue "The wire at its own cost"): 1 env <= 1.3x, 16 envs <= 1.6x.

    python bench/remote_step.py [--steps 2000] [--rounds 4] [--against REV] [--plain] [--guard]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import textwrap
import time
from contextlib import ExitStack
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _bus as bus
from _results import latency_ms, save_results
from _revision import revision

KINDS = ("bare", "1 env", "16 envs", "1 env, generic")
TARGETS = {"1 env": 1.3, "16 envs": 1.6}
ECHO_KEY = "lf/sim/bench-echo/echo/step"  # the keys of worker "echo" of task "bench-echo", where it may answer
ECHO = textwrap.dedent(
    f"""
    import sys, threading
    from linguafluid.bus.session import open_session
    session = open_session(connect=[sys.argv[1]], wait_s=30)
    reply = b"\\x00" * 64
    queryable = session.declare_queryable("{ECHO_KEY}", lambda query: query.reply(query.key_expr, reply))
    print("ready", flush=True)
    threading.Event().wait()
    """
)


def workers(variant: str) -> dict[str, str]:
    """The variant's workers (name: task): pendulum with 1 and 16 envs, Pendulum-v1 as a derived task; the echo."""
    return {
        f"{variant}-1": "pendulum",
        f"{variant}-16": "pendulum",
        f"{variant}-g": "gym-pendulum",
        "echo": "bench-echo",
    }


def start_workers(router: str, variant: str, pythonpath: str | None) -> list[subprocess.Popen[bytes]]:
    """The variant's three workers, each with its own credentials (or, an older revision's, the shared role)."""
    common = ["--connect", router, "--frame-fps", "0"]
    argvs = [["--task", "pendulum", "--envs", str(n), "--id", f"{variant}-{n}", *common] for n in (1, 16)]
    argvs.append(["--task", "gym-pendulum", "--env-id", "Pendulum-v1", "--id", f"{variant}-g", *common])
    return [
        bus.spawn(
            "-m", "linguafluid.sim", *argv, pythonpath=pythonpath, router=router, role=bus.worker_role(argv[5], router)
        )
        for argv in argvs
    ]


def probe(router: str, variant: str, steps: int) -> dict[str, list[float]]:
    """In a probe process: round trips in seconds of each kind, against the variant's workers."""
    from linguafluid.bus.session import open_session
    from linguafluid.trainer.remote import RemoteVecEnv  # the documented path, which every revision has

    session = open_session(connect=[router], wait_s=30)
    envs = {
        "1 env": RemoteVecEnv("pendulum", session=session, workers=[f"{variant}-1"]),
        "16 envs": RemoteVecEnv("pendulum", session=session, workers=[f"{variant}-16"]),
        "1 env, generic": RemoteVecEnv("gym-pendulum", session=session, workers=[f"{variant}-g"]),
    }
    querier = session.declare_querier(ECHO_KEY, timeout=5.0, express=True)
    rng = np.random.default_rng(0)

    def bare(count: int) -> list[float]:
        payload, trips = b"\x00" * 32, []
        for _ in range(count):
            tick = time.perf_counter()
            for reply in querier.get(payload=payload):
                reply.ok.payload.to_bytes()
                break
            trips.append(time.perf_counter() - tick)
        return trips

    def stepped(env: RemoteVecEnv, count: int) -> list[float]:
        actions = rng.uniform(-2, 2, (count, env.num_envs, 1)).astype(np.float32)
        trips = []
        for i in range(count):
            tick = time.perf_counter()
            env.step(actions[i])
            trips.append(time.perf_counter() - tick)
        return trips

    for env in envs.values():
        env.reset()
        stepped(env, 200)  # warm up
    bare(200)
    trips = {"bare": bare(steps), **{kind: stepped(env, steps) for kind, env in envs.items()}}
    for env in envs.values():
        env.close()
    querier.undeclare()
    session.close()
    return trips


def _run_probe(router: str, variant: str, pythonpath: str | None, steps: int) -> dict[str, list[float]]:
    command = [sys.executable, __file__, "--probe", router, "--variant", variant, "--steps", str(steps)]
    env = bus.role_env("trainer", pythonpath, router)
    result = subprocess.run(command, env=env, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"the {variant} probe failed:\n{result.stderr[-3000:]}")
    return json.loads(result.stdout.strip().splitlines()[-1])


def measure(
    steps: int,
    rounds: int,
    against: str | None = None,
    plain: bool = False,
    guard: bool = False,
    local: bool = False,
) -> dict[str, dict[str, list[float]]]:
    """Round trips in seconds per variant ("new": this tree; "old": `against`; "plain": this tree over plain TCP)
    and kind (routers, echoes and workers started here), the variants' probes alternating round by round."""
    with ExitStack() as stack:
        codes: dict[str, str | None] = {"new": None}
        if against:
            codes["old"] = stack.enter_context(revision(against))
        if plain:
            codes["plain"] = None
        if guard:
            codes["guard"] = None
        if local:
            codes["local"] = None
        variants, echoes = {}, []  # variant: (its router's endpoint, its code)
        for variant, pythonpath in codes.items():  # a router each: its code's access control, TLS or plain
            tls = variant != "plain"
            router, processes = stack.enter_context(
                bus.router(
                    tls=tls,
                    workers=workers(variant),
                    pythonpath=pythonpath,
                    guard=variant in ("guard", "local"),
                    local_socket=variant == "local",
                )
            )
            echoes.append(
                bus.spawn(
                    "-c", ECHO, router, stdout=subprocess.PIPE, router=router, role=bus.worker_role("echo", router)
                )
            )
            processes += [echoes[-1], *start_workers(router, variant, pythonpath)]
            variants[variant] = (router, pythonpath)
        for echo in echoes:
            assert echo.stdout is not None and echo.stdout.readline().strip() == b"ready"
        trips: dict[str, dict[str, list[float]]] = {variant: {kind: [] for kind in KINDS} for variant in variants}
        for _ in range(rounds):
            for variant, (router, pythonpath) in variants.items():
                for kind, values in _run_probe(router, variant, pythonpath, steps).items():
                    trips[variant][kind] += values
        return trips


def report(trips: dict[str, dict[str, list[float]]], steps: int, rounds: int) -> dict[str, float]:
    """Prints p50, p95 and the ratio to the bare query of each kind and variant, and new / old; returns them for
    the results file (keys of the "new" variant unprefixed)."""
    print(f"through one locked router, {rounds} rounds x {steps} requests of each kind, alternating:")
    results: dict[str, float] = {}
    stats = {variant: {kind: latency_ms(values) for kind, values in kinds.items()} for variant, kinds in trips.items()}
    for variant, kinds in stats.items():
        bare = kinds["bare"]["p50_ms"]
        print(f"{variant}:")
        for kind, latency in kinds.items():
            p50, p95 = latency["p50_ms"], latency["p95_ms"]
            ratio = p50 / bare
            target = f" (target <= {TARGETS[kind]}x)" if kind in TARGETS else ""
            print(f"  {kind:>14}: p50 {p50:.3f} ms, p95 {p95:.3f} ms   {ratio:.2f}x the bare query{target}")
            key = ("" if variant == "new" else f"{variant}_") + kind.replace(", ", "_").replace(" ", "_")
            results |= {f"{key}_p50_ms": p50, f"{key}_p95_ms": p95, f"{key}_ratio": ratio}
    for other, label in (
        ("old", "new / old"),
        ("plain", "TLS / plain TCP"),
        ("guard", "direct / guarded"),
        ("local", "direct / the local socket"),
    ):
        if other in stats:
            print(f"{label}, p50:")
            for kind in KINDS:
                ratio = stats["new"][kind]["p50_ms"] / stats[other][kind]["p50_ms"]
                print(f"  {kind:>14}: {ratio:.2f}")
                results[f"new_over_{other}_{kind.replace(', ', '_').replace(' ', '_')}"] = ratio
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=2000, help="requests of each kind per round")
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--against", default=None, metavar="REV", help="also the code of this git revision")
    parser.add_argument("--plain", action="store_true", help="also this tree over plain TCP (what TLS costs)")
    parser.add_argument("--guard", action="store_true", help="also this tree behind the router's guard (its cost)")
    parser.add_argument("--local", action="store_true", help="also this tree on the router's local socket")
    parser.add_argument("--json", type=Path, default=Path("bench/results/remote_step.json"))
    parser.add_argument("--probe", default=None, metavar="ROUTER", help=argparse.SUPPRESS)
    parser.add_argument("--variant", default="new", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.probe:
        print(json.dumps(probe(args.probe, args.variant, args.steps)))
        return
    trips = measure(args.steps, args.rounds, args.against, args.plain, args.guard, args.local)
    record = report(trips, args.steps, args.rounds)
    save_results(args.json, against=args.against, plain=args.plain, guard=args.guard, local=args.local, **record)


if __name__ == "__main__":
    main()
