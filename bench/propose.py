"""What `prompts propose` costs on a classic-control task, from a cold embedder (a fresh process: nothing cached),
with the paper's model: rollouts, building the candidates, embedding their sentences, judging and ranking. Prints
the wall time of each part and the cost per candidate and per distinct sentence. Target (issue "Your own task"):
a few hundred states and up to ~50 candidates in under 2 minutes on this machine.

    python bench/propose.py [--model all-mpnet-base-v2] [--states 600] [--rollout-steps 12000]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from linguafluid.client import RewardClient
from linguafluid.local import local_embedder
from linguafluid.spec.quantities import parse_quantity
from linguafluid.trainer.prompts.propose import propose

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import save_results

ACROBOT = "tip_height=-obs[0] - (obs[0]*obs[2] - obs[1]*obs[3])@2"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", default="all-mpnet-base-v2")
    parser.add_argument("--states", type=int, default=600)
    parser.add_argument("--rollout-steps", type=int, default=12000)
    parser.add_argument("--json", type=Path, default=Path("bench/results/propose.json"))
    args = parser.parse_args()
    with local_embedder(args.model) as url, RewardClient(url, timeout_s=600) as client:
        started = time.perf_counter()
        run = propose(
            "Acrobot-v1",
            "The tip of the arm swings high above the bar",
            [parse_quantity(ACROBOT)],
            client=client,
            rollout_steps=args.rollout_steps,
            states=args.states,
        )
        wall = time.perf_counter() - started
    candidates = len(run.ranked)
    print(f"Acrobot-v1, {args.model}, cold cache: {candidates} candidates on {run.judged_states} states")
    print(f"  {run.rollout_steps} rollout steps, {run.sentences_embedded} distinct sentences embedded")
    print(f"  {wall:.1f} s in all (target < 120 s): {1000 * wall / candidates:.0f} ms per candidate, ")
    print(f"  {1000 * wall / max(run.sentences_embedded, 1):.1f} ms per distinct sentence")
    print(f"  winner: {run.ranked[0].name} ({run.ranked[0].verdict})")
    save_results(
        args.json,
        model=args.model,
        candidates=candidates,
        judged_states=run.judged_states,
        sentences=run.sentences_embedded,
        wall_s=wall,
        per_candidate_ms=1000 * wall / candidates,
    )


if __name__ == "__main__":
    main()
