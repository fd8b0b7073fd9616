"""Training cost on the pendulum, side by side in one run.

Default: the semantic reward's cost. Physical reward; semantic reward (all-mpnet-base-v2, the default config's
template) with a cold embedder cache; with --warm, the same run again with the cache warm. Prints wall time,
env-steps/s, the embedder cache hit rate, and the ratios to the physical run.

--zenoh: the transport's cost. Physical reward, in-process (`--local`) against the same training through a Zenoh
router to one worker hosting the run's envs (router and worker started here), in turn, --rounds times each; prints
env-steps/s of each and the ratio remote / local (the target is 0.8 or more at 20k steps).

Usage: python bench/train.py [--timesteps 1000000] [--config configs/pendulum.yaml] [--warm] [--no-compile]
       python bench/train.py --zenoh [--timesteps 20000] [--envs 1] [--rounds 2]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _bus as bus
from _results import save_results
from linguafluid.local import local_embedder
from linguafluid.trainer.config import load_config
from linguafluid.trainer.train import TrainOptions, train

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
) -> dict:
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
    )
    return json.loads((train(options) / "run.json").read_text())


def zenoh_against_local(config: Path, timesteps: int, envs: int, rounds: int) -> dict:
    task = load_config(config).task
    rates: dict[str, list[float]] = {"local": [], "zenoh": []}
    with bus.router() as (router, processes), tempfile.TemporaryDirectory() as scratch:
        worker = ["--task", task, "--envs", str(envs), "--id", "bench-train", "--connect", router, "--frame-fps", "0"]
        processes.append(bus.spawn("-m", "linguafluid.sim", *worker))
        runs = Path(scratch) / "runs"
        for _ in range(rounds):
            local = run(config, runs, "physical", timesteps, None, n_envs=envs)
            remote = run(config, runs, "physical", timesteps, None, connect=[router])
            rates["local"].append(local["env_steps_per_s"])
            rates["zenoh"].append(remote["env_steps_per_s"])
    ratios = [z / loc for z, loc in zip(rates["zenoh"], rates["local"], strict=True)]
    print(f"{task} PPO, physical reward, {timesteps} steps, {envs} env(s): in-process against one worker via a router")
    for i, ratio in enumerate(ratios):
        print(
            f"round {i + 1}: local {rates['local'][i]:7.0f} env-steps/s, zenoh {rates['zenoh'][i]:7.0f} env-steps/s, "
            f"zenoh / local {ratio:.2f}"
        )
    return {"timesteps": timesteps, "envs": envs, "rates": rates, "ratios": ratios}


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
    parser.add_argument("--rounds", type=int, default=2, help="--zenoh: rounds of (local, zenoh)")
    args = parser.parse_args()
    if args.zenoh:
        timesteps = args.timesteps if args.timesteps != DEFAULT_TIMESTEPS else 20_000
        figures = zenoh_against_local(args.config, timesteps, args.envs, args.rounds)
        save_results(args.json or ROOT / "bench" / "results" / "train-zenoh.json", config=str(args.config), **figures)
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
