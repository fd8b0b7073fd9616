"""Latency of a reward spec against plain `/reward`, side by side in one run, over real HTTP: a batch of 256 raw
pendulum observations through `POST /v1/specs/{id}/rewards` (the service describes each state, applies the
default config's contrast transform and answers sentences too) against 256 cached descriptions through `POST /reward`
(raw cosines: the client described them). Every text is cached, so this is the service's own cost per batch.

    python bench/specs.py                       # starts an embedder serving all-mpnet-base-v2
    python bench/specs.py --embedder http://127.0.0.1:8100 --rounds 400
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from contextlib import nullcontext
from pathlib import Path

import httpx
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import latency_ms, save_results

ROOT = Path(__file__).resolve().parents[1]


def pendulum_batch(rng: np.random.Generator, n: int) -> list[list[float]]:
    theta, theta_dot = rng.uniform(-math.pi, math.pi, n), rng.uniform(-8, 8, n)
    return np.stack([np.cos(theta), np.sin(theta), theta_dot], axis=1).tolist()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--embedder", default=None, help="a running embedder (else one starts)")
    parser.add_argument("--batch", type=int, default=256)
    parser.add_argument("--rounds", type=int, default=300, help="requests of each kind, interleaved")
    parser.add_argument("--json", type=Path, default=ROOT / "bench" / "results" / "specs.json")
    args = parser.parse_args()
    from linguafluid.local import local_embedder
    from linguafluid.spec import RewardSpec

    spec = RewardSpec.from_file(ROOT / "configs" / "pendulum.yaml")
    server = nullcontext(args.embedder) if args.embedder else local_embedder("all-mpnet-base-v2", timeout=600)
    rng = np.random.default_rng(0)
    with server as url, httpx.Client(base_url=url, timeout=60) as http:
        spec_id = http.post("/v1/specs", json=spec.model_dump(exclude_none=True)).json()["id"]
        batches = [pendulum_batch(rng, args.batch) for _ in range(8)]
        template = spec.template.build()
        descriptions = [[template.describe(np.array(o), {}) for o in batch] for batch in batches]
        for batch, texts in zip(batches, descriptions, strict=True):  # warm both paths: every text cached
            http.post(f"/v1/specs/{spec_id}/rewards", json={"observations": batch}).raise_for_status()
            http.post("/reward", json={"goal": spec.goal, "descriptions": texts}).raise_for_status()
        # bodies serialised before the clock starts: what is timed is the request, the service and the answer
        requests = {
            "spec": (f"/v1/specs/{spec_id}/rewards", [json.dumps({"observations": batch}) for batch in batches]),
            "reward": ("/reward", [json.dumps({"goal": spec.goal, "descriptions": texts}) for texts in descriptions]),
        }
        timings: dict[str, list[float]] = {"spec": [], "reward": []}
        for i in range(args.rounds):
            for kind in ("spec", "reward") if i % 2 == 0 else ("reward", "spec"):
                path, bodies = requests[kind]
                start = time.perf_counter()
                response = http.post(path, content=bodies[i % 8], headers=JSON)
                response.raise_for_status()
                timings[kind].append(time.perf_counter() - start)
    spec_stats, reward_stats = latency_ms(timings["spec"]), latency_ms(timings["reward"])
    ratio = spec_stats["p50_ms"] / reward_stats["p50_ms"]
    print(f"{args.batch} cached states, {args.rounds} requests each, interleaved:")
    print(
        f"  POST /v1/specs/{{id}}/rewards (observations, contrast): p50 {spec_stats['p50_ms']:.2f} ms, "
        f"p95 {spec_stats['p95_ms']:.2f} ms"
    )
    print(
        f"  POST /reward (descriptions, raw cosine):               p50 {reward_stats['p50_ms']:.2f} ms, "
        f"p95 {reward_stats['p95_ms']:.2f} ms"
    )
    print(f"  spec p50 / reward p50: {ratio:.2f}x (target <= 1.5x)")
    save_results(args.json, batch=args.batch, rounds=args.rounds, spec=spec_stats, reward=reward_stats, ratio=ratio)


JSON = {"content-type": "application/json"}

if __name__ == "__main__":
    main()
