"""Training cost of the semantic reward on the pendulum, side by side in one run:

physical reward; semantic reward (all-mpnet-base-v2, the default config's template) with a cold embedder cache;
with --warm, the same run again with the cache warm. Prints wall time, env-steps/s, the embedder cache hit rate,
and the ratios to the physical run.

Usage: python bench/train.py [--timesteps 1000000] [--config configs/pendulum.yaml] [--warm] [--no-compile]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import save_results
from linguafluid.local import local_embedder
from linguafluid.trainer.train import TrainOptions, train

ROOT = Path(__file__).resolve().parents[1]


def run(config: Path, runs: Path, reward: str, timesteps: int, url: str | None) -> dict:
    options = TrainOptions(
        config_path=config,
        reward=reward,
        timesteps=timesteps,
        seed=0,
        local=True,
        runs_dir=runs,
        progress_bar=False,
        embedder_url=url,
        checkpoint_every=10**9,
    )
    return json.loads((train(options) / "run.json").read_text())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--timesteps", type=int, default=1_000_000)
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "pendulum.yaml")
    parser.add_argument("--warm", action="store_true", help="also a second semantic run on the warm cache")
    parser.add_argument("--model", default="all-mpnet-base-v2")
    parser.add_argument("--no-compile", action="store_true")
    parser.add_argument("--json", type=Path, default=ROOT / "bench" / "results" / "train.json")
    args = parser.parse_args()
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
