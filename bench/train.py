"""Training cost of the semantic reward on the pendulum, side by side in one run:

physical reward; semantic reward (all-mpnet-base-v2) with a cold embedder cache; the same run again with a warm one.
Prints wall time, env-steps/s, the embedder cache hit rate, and the ratios to the physical run.

Usage: python bench/train.py [--timesteps 20000] [--model all-mpnet-base-v2] [--no-compile]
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


def run(runs: Path, reward: str, timesteps: int, url: str | None) -> dict:
    options = TrainOptions(
        config_path=Path("configs/pendulum.yaml"),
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
    parser.add_argument("--timesteps", type=int, default=20_000)
    parser.add_argument("--model", default="all-mpnet-base-v2")
    parser.add_argument("--no-compile", action="store_true")
    parser.add_argument("--json", type=Path, default=Path("bench/results/train.json"))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        runs = Path(scratch) / "runs"
        physical = run(runs, "physical", args.timesteps, None)
        settings = {"compile": "false" if args.no_compile else "true", "cache_dir": str(Path(scratch) / "cache")}
        with local_embedder(args.model, **settings) as url:
            cold = run(runs, "semantic", args.timesteps, url)
            warm = run(runs, "semantic", args.timesteps, url)
    rows = [("physical reward", physical), ("semantic, cold cache", cold), ("semantic, warm cache", warm)]
    print(f"pendulum PPO, {args.timesteps} steps, semantic reward from {args.model}")
    for label, record in rows:
        hit = record["embedder_cache_hit_rate"]
        print(
            f"{label:22s} {record['wall_time_s']:8.1f} s  {record['env_steps_per_s']:8.0f} env-steps/s  "
            f"{record['wall_time_s'] / physical['wall_time_s']:5.2f}x physical  "
            f"cache hits {'-' if hit is None else f'{hit:.0%}'}"
        )
    save_results(args.json, timesteps=args.timesteps, physical=physical, semantic_cold=cold, semantic_warm=warm)


if __name__ == "__main__":
    main()
