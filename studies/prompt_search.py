"""The prompt search: every candidate reward in configs/prompt-search/<task>.yaml through the prompt lab, against a
local embedder serving both models; reports (table, verdicts, JSON, relationship and profile plots) into
docs/results/prompt-search/<task>/. The reading of the results is docs/results/prompt-search.md.

    python -m studies.prompt_search                  # every task that has a candidates file
    python -m studies.prompt_search pendulum --embedder http://127.0.0.1:8100   # reuse a running embedder
"""

from __future__ import annotations

import argparse
from contextlib import nullcontext
from pathlib import Path

from linguafluid.local import local_embedder
from linguafluid.trainer.__main__ import main as trainer_main

ROOT = Path(__file__).resolve().parents[1]
SEARCH = ROOT / "configs" / "prompt-search"
MODELS = "all-mpnet-base-v2,all-MiniLM-L6-v2"
ROLLOUT_STATES = {"pendulum": 2000, "burgers": 2000, "cylinder": 300}
SENTENCE_STEPS = {"pendulum": 100_000}  # long rollouts only where steps are cheap


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("tasks", nargs="*", default=sorted(p.stem for p in SEARCH.glob("*.yaml")))
    parser.add_argument("--embedder", default=None, help="a running embedder serving both models (else one starts)")
    args = parser.parse_args()
    server = nullcontext(args.embedder) if args.embedder else local_embedder(MODELS, timeout=600)
    with server as url:
        for task in args.tasks:
            trainer_main(
                [
                    "prompts",
                    "--config",
                    str(ROOT / "configs" / f"{task}.yaml"),
                    "--candidates",
                    str(SEARCH / f"{task}.yaml"),
                    "--states",
                    str(ROLLOUT_STATES.get(task, 2000)),
                    "--sentence-steps",
                    str(SENTENCE_STEPS.get(task, 0)),
                    "--embedder",
                    url,
                    "--out",
                    str(ROOT / "docs" / "results" / "prompt-search" / task),
                ]
            )


if __name__ == "__main__":
    main()
