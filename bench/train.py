"""Training cost on the pendulum, side by side in one run.

Default: the semantic reward's cost. Physical reward; semantic reward (all-mpnet-base-v2, the default config's
template) with a cold embedder cache; with --warm, the same run again with the cache warm. Prints wall time,
env-steps/s, the embedder cache hit rate, and the ratios to the physical run.

--zenoh: the transport's cost. Physical reward, in-process (`--local`) against the same training through a Zenoh
router locked as `make run` locks it, to one worker hosting the run's envs (router and worker started here): with
each step sent before the last one's bookkeeping (the default) and without (`--no-overlap`), through the router's
guard (HAProxy), on its local socket (as `make run` runs it), and with --against REV the code of that revision too
(its router and credentials, its worker and its trainer). Variants alternate, --rounds times each, each run a
process of its own (this file with `--probe`, so each imports its own revision's code); prints env-steps/s of each
and its ratio to in-process (the targets: 0.65 or more at 1 env, 1.0 or more at 16).

--against REV without --zenoh: the reward path's cost, old against new. Physical reward, then the semantic reward
with this tree's trainer and with REV's, alternating (--rounds each), each run a process of its own and
each semantic run with a cold embedder of its own; prints wall times, their ratios to physical, and new / old.

Usage: python bench/train.py [--timesteps 1000000] [--config configs/pendulum.yaml] [--warm] [--no-compile]
       python bench/train.py --against REV [--timesteps 100000] [--rounds 2]
       python bench/train.py --zenoh [--timesteps 20000] [--envs 1] [--rounds 2] [--against REV]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from contextlib import ExitStack
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _bus as bus
from _results import save_results
from _revision import revision
from linguafluid.local import local_embedder
from linguafluid.trainer.config import load_config

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_TIMESTEPS = 1_000_000


def run(
    config: Path,
    runs: Path,
    reward: str,
    timesteps: int,
    url: str | None,
    *,
    connect: list[str] | None = None,
    n_envs: int | None = None,
    overlap: bool | None = None,
) -> dict:
    """One training run in this process; its run.json. `overlap` None: the code's default (a revision before the
    option has none)."""
    from linguafluid.trainer.train import TrainOptions, train

    extra = {} if overlap is None else {"overlap_steps": overlap}
    options = TrainOptions(
        config_path=config,
        reward=reward,
        timesteps=timesteps,
        seed=0,
        local=connect is None,
        connect=connect,
        n_envs=n_envs,
        runs_dir=runs,
        progress_bar=False,
        embedder_url=url,
        checkpoint_every=10**9,
        **extra,
    )
    return json.loads((train(options) / "run.json").read_text())


# variant -> (over Zenoh, overlap, code: "new" is this tree, "old" the --against revision, "guard" this tree on a
# router behind its guard, "local" the same with the worker and trainer on its local socket, as `make run` runs it)
VARIANTS = {
    "local": (False, None, "new"),
    "zenoh": (True, None, "new"),
    "zenoh, no overlap": (True, False, "new"),
    "zenoh, guard": (True, None, "guard"),
    "zenoh, local socket": (True, None, "local"),
    "zenoh, old": (True, None, "old"),
}


def _probe_run(arguments: dict, pythonpath: str | None, *, router: str | None = None) -> dict:
    """`run` in a process of its own, with `pythonpath`'s code (as a trainer of the bench bus `router`, where
    given)."""
    command = [sys.executable, __file__, "--probe", json.dumps(arguments)]
    env = bus.role_env("trainer", pythonpath, router) if router else {**os.environ, "PYTHONPATH": pythonpath or ""}
    result = subprocess.run(command, env=env, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"a training probe failed:\n{result.stderr[-3000:]}")
    return json.loads(result.stdout.strip().splitlines()[-1])


def zenoh_against_local(config: Path, timesteps: int, envs: int, rounds: int, against: str | None) -> dict:
    task = load_config(config).task
    names = [name for name, (_, _, code) in VARIANTS.items() if code != "old" or against]
    rates: dict[str, list[float]] = {name: [] for name in names}
    with tempfile.TemporaryDirectory() as scratch, ExitStack() as stack:
        paths = {"new": None, "guard": None, "local": None}
        paths["old"] = stack.enter_context(revision(against)) if against else None
        routers = {  # each code's own bus: its router, credentials and access control
            code: stack.enter_context(
                bus.router(
                    workers={"bench-train": task},
                    pythonpath=path,
                    guard=code in ("guard", "local"),
                    local_socket=code == "local",
                )
            )[0]
            for code, path in paths.items()
            if code != "old" or against
        }
        for _ in range(rounds):
            for name in names:
                remote, overlap, code = VARIANTS[name]
                router = routers[code]
                worker = None
                if remote:  # a worker of the variant's code for this run only: a trainer uses every live worker
                    argv = ["--task", task, "--envs", str(envs), "--id", "bench-train", "--connect", router]
                    role = bus.worker_role("bench-train", router)
                    worker = bus.spawn(
                        "-m",
                        "linguafluid.sim",
                        *argv,
                        "--frame-fps",
                        "0",
                        pythonpath=paths[code],
                        role=role,
                        router=router,
                    )
                arguments = {
                    "config": str(config),
                    "runs": str(Path(scratch) / "runs"),
                    "timesteps": timesteps,
                    "envs": envs,
                    "connect": [router] if remote else None,
                    "overlap": overlap,
                }
                try:
                    rates[name].append(_probe_run(arguments, paths[code], router=router)["env_steps_per_s"])
                finally:
                    if worker is not None:
                        worker.terminate()
                        worker.wait(timeout=20)
    ratios = {name: [r / loc for r, loc in zip(rates[name], rates["local"], strict=True)] for name in names}
    print(f"{task} PPO, physical reward, {timesteps} steps, {envs} env(s): in-process against one worker via a router")
    for i in range(rounds):
        cells = ", ".join(f"{name} {rates[name][i]:6.0f}/s ({ratios[name][i]:.2f}x)" for name in names)
        print(f"round {i + 1}: {cells}")
    for name in names[1:]:
        print(f"{name:>18} / local: mean {sum(ratios[name]) / rounds:.2f} (target >= {0.65 if envs == 1 else 1.0})")
    return {"timesteps": timesteps, "envs": envs, "against": against, "rates": rates, "ratios": ratios}


def semantic_against(config: Path, timesteps: int, rounds: int, against: str, model: str) -> dict:
    """Physical reward, the semantic reward with this tree's trainer and with `against`'s, alternating, each run a
    process of its own and each semantic run with an embedder of its own on a cold cache (this tree's embedder: the
    routes both trainers use are served by it)."""
    names = ["physical", "semantic", "semantic, old"]
    records: dict[str, list[dict]] = {name: [] for name in names}
    with tempfile.TemporaryDirectory() as scratch, revision(against) as old:
        for round_ in range(rounds):
            for name in names:
                arguments = {"config": str(config), "runs": str(Path(scratch) / "runs"), "timesteps": timesteps}
                arguments |= {"envs": None, "connect": None, "overlap": None, "reward": name.split(",")[0]}
                code = old if name.endswith("old") else None
                if name == "physical":
                    records[name].append(_probe_run(arguments, code))
                    continue
                cache = str(Path(scratch) / f"cache-{round_}-{len(records[name])}-{name[-3:]}")
                with local_embedder(model, compile="false", cache_dir=cache) as url:
                    records[name].append(_probe_run({**arguments, "url": url}, code))
    print(f"pendulum PPO, {timesteps} steps, {config.name}, semantic reward from {model}: this tree against {against}")
    for i in range(rounds):
        base = records["physical"][i]["wall_time_s"]
        cells = ", ".join(
            f"{name} {records[name][i]['wall_time_s']:6.1f} s ({records[name][i]['wall_time_s'] / base:.2f}x)"
            for name in names
        )
        print(f"round {i + 1}: {cells}")
    new = [r["wall_time_s"] for r in records["semantic"]]
    old_times = [r["wall_time_s"] for r in records["semantic, old"]]
    ratio = sum(n / o for n, o in zip(new, old_times, strict=True)) / rounds
    print(f"semantic (this tree) / semantic ({against}): mean {ratio:.2f}")
    hits = [r.get("embedder_cache_hit_rate") for r in records["semantic"]]
    print(f"this tree's sentence-cache hit rate per round: {', '.join(f'{h:.1%}' for h in hits if h is not None)}")
    return {"timesteps": timesteps, "against": against, "model": model, "records": records, "new_over_old": ratio}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--timesteps", type=int, default=DEFAULT_TIMESTEPS, help="default 1e6 (20k with --zenoh)")
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "pendulum.yaml")
    parser.add_argument("--warm", action="store_true", help="also a second semantic run on the warm cache")
    parser.add_argument("--model", default="all-mpnet-base-v2")
    parser.add_argument("--no-compile", action="store_true")
    parser.add_argument("--json", type=Path, default=None, help="default: bench/results/train[-zenoh].json")
    parser.add_argument("--zenoh", action="store_true", help="local against one worker through a router")
    parser.add_argument("--envs", type=int, default=1, help="--zenoh: envs in-process and on the worker")
    parser.add_argument("--rounds", type=int, default=2, help="--zenoh, --against: rounds of every variant")
    parser.add_argument(
        "--against",
        default=None,
        metavar="REV",
        help="also the code of this git revision (its trainer; --zenoh: and worker)",
    )
    parser.add_argument("--rounds-semantic", type=int, default=2, help="--against without --zenoh: rounds")
    parser.add_argument("--probe", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.probe:
        probe = json.loads(args.probe)
        print(
            json.dumps(
                run(
                    Path(probe["config"]),
                    Path(probe["runs"]),
                    probe.get("reward", "physical"),
                    probe["timesteps"],
                    probe.get("url"),
                    connect=probe["connect"],
                    n_envs=probe["envs"],
                    overlap=probe["overlap"],
                )
            )
        )
        return
    if args.zenoh:
        timesteps = args.timesteps if args.timesteps != DEFAULT_TIMESTEPS else 20_000
        figures = zenoh_against_local(args.config, timesteps, args.envs, args.rounds, args.against)
        save_results(args.json or ROOT / "bench" / "results" / "train-zenoh.json", config=str(args.config), **figures)
        return
    if args.against:
        timesteps = args.timesteps if args.timesteps != DEFAULT_TIMESTEPS else 100_000
        figures = semantic_against(args.config, timesteps, args.rounds, args.against, args.model)
        save_results(args.json or ROOT / "bench" / "results" / "train-against.json", config=str(args.config), **figures)
        return
    args.json = args.json or ROOT / "bench" / "results" / "train.json"
    with tempfile.TemporaryDirectory() as scratch:
        runs = Path(scratch) / "runs"
        physical = run(args.config, runs, "physical", args.timesteps, None)
        settings = {"compile": "false" if args.no_compile else "true", "cache_dir": str(Path(scratch) / "cache")}
        with local_embedder(args.model, **settings) as url:
            cold = run(args.config, runs, "semantic", args.timesteps, url)
            warm = run(args.config, runs, "semantic", args.timesteps, url) if args.warm else None
    rows = [("physical reward", physical), ("semantic, cold cache", cold)] + (
        [("semantic, warm cache", warm)] if warm else []
    )
    print(f"pendulum PPO, {args.timesteps} steps, {args.config.name}, semantic reward from {args.model}")
    for label, record in rows:
        hit = record["embedder_cache_hit_rate"]
        print(
            f"{label:22s} {record['wall_time_s']:8.1f} s  {record['env_steps_per_s']:8.0f} env-steps/s  "
            f"{record['wall_time_s'] / physical['wall_time_s']:5.2f}x physical  "
            f"cache hits {'-' if hit is None else f'{hit:.0%}'}"
        )
    save_results(
        args.json,
        config=str(args.config.relative_to(ROOT) if args.config.is_relative_to(ROOT) else args.config),
        timesteps=args.timesteps,
        physical=physical,
        semantic_cold=cold,
        semantic_warm=warm,
        cold_over_physical=cold["wall_time_s"] / physical["wall_time_s"],
    )


if __name__ == "__main__":
    main()
