"""What `prompts propose --refine` costs on a classic-control task (CartPole-v1), with a fresh embedder (nothing
cached):

1. the whole command with its default budgets (8 candidates a round, 8,192 steps a first rung, 3 rungs) and two
   rounds on `--parallel 2`: wall time (target: at most 15 minutes on 2 cores), the winner, its fitness;
2. trials side by side: the same 4 candidates trained `--budget` steps each (one rung: no pruning, the same work)
   on 1 process, on N processes, and on 1 again (the embedder's cache then as warm as for N), each process a fresh
   one with one torch thread: the trained steps per second of each, and N processes' rate over N times one's
   (target: at least 0.8).

    python bench/refine.py [--model all-mpnet-base-v2] [--parallel 2] [--budget 32768]
"""

from __future__ import annotations

import argparse
import multiprocessing
import sys
import time
from pathlib import Path
from tempfile import TemporaryDirectory

from linguafluid.local import local_embedder
from linguafluid.trainer.__main__ import main as linguafluid
from linguafluid.trainer.prompts.trials import (
    RefineSettings,
    open_storage,
    round_study,
    run_round_trials,
    work_on_round,
)

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import save_results

GOAL = "The pole is upright and the cart is centred"
QUANTITIES = ["--quantity", "tilt=abs(obs[2])@0", "--quantity", "offset=abs(obs[0])@0"]


def trials_rate(round_dir: Path, storage: Path, budget: int, parallel: int, url: str) -> float:
    """Trained steps per second of ranks 1-4 trained `budget` steps each on `parallel` processes, each a fresh
    process with one torch thread (as `--parallel` runs them), the processes' start included."""
    settings = RefineSettings(rounds=1, budget=budget, rungs=1, keep=4, parallel=parallel)
    study = round_study(open_storage(str(storage)), 0, settings)
    for rank in range(1, 5):
        study.enqueue_trial({"rank": rank})
    started = time.perf_counter()
    if parallel > 1:
        run_round_trials(str(storage), 0, round_dir, settings, url)
    else:
        pool = multiprocessing.get_context("spawn").Pool(1)
        pool.apply(work_on_round, (str(storage), 0, round_dir, settings, url, 1))
        pool.close()
        pool.join()
    return 4 * budget / (time.perf_counter() - started)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", default="all-mpnet-base-v2")
    parser.add_argument("--parallel", type=int, default=2)
    parser.add_argument("--budget", type=int, default=32768, help="each trial's steps, side by side (32768)")
    parser.add_argument("--json", type=Path, default=None, help="default: bench/results/refine-<model>.json")
    args = parser.parse_args()
    with TemporaryDirectory() as folder, local_embedder(args.model) as url:
        out = Path(folder) / "refine"
        started = time.perf_counter()
        command = ["prompts", "propose", "--env-id", "CartPole-v1", "--goal", GOAL, *QUANTITIES, "--model", args.model]
        linguafluid([*command, "--embedder", url, "--out", str(out), "--refine", "2", "--parallel", str(args.parallel)])
        wall = time.perf_counter() - started
        winner = (out / "config.yaml").read_text().splitlines()[:2]
        rates = {}
        sides = (("1 process, cold", 1), (f"{args.parallel} processes", args.parallel), ("1 process", 1))
        for label, parallel in sides:
            storage = Path(folder) / f"scaling-{len(rates)}.journal"
            rates[label] = trials_rate(out / "round-0", storage, args.budget, parallel, url)
    ratio = rates[f"{args.parallel} processes"] / (args.parallel * rates["1 process"])
    print(f"\nCartPole-v1, {args.model}: propose + 2 rounds of refinement on {args.parallel} processes in {wall:.0f} s")
    print("  (target: at most 900 s)\n  " + "\n  ".join(winner))
    for label, rate in rates.items():
        print(f"  trials, {label}: {rate:,.0f} trained steps/s")
    print(f"  {args.parallel} processes / ({args.parallel} x 1 process): {ratio:.2f} (target: at least 0.8)")
    save_results(
        args.json or Path(f"bench/results/refine-{args.model}.json"),
        model=args.model,
        wall_s=wall,
        winner=winner,
        steps_per_s=rates,
        parallel=args.parallel,
        scaling=ratio,
    )


if __name__ == "__main__":
    main()
