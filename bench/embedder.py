"""Embedder throughput and latency, measured side by side in one run against the real service over HTTP.

(a) raw SentenceTransformer.encode, fp32, batch 64, in-process        sentences/s (the baseline)
(b) the service, uncached, 64 descriptions per /reward request        rewards/s
(c) the service, cached, 256 descriptions per request                 rewards/s
(d) single-description requests, cached                               latency p50 / p99
(e) 8 concurrent clients of single-description requests, uncached     rewards/s (shows coalescing)

Usage: python bench/embedder.py [--model all-mpnet-base-v2] [--seconds 10]
"""

from __future__ import annotations

import argparse
import itertools
import platform
import statistics
import sys
import threading
import time
from pathlib import Path

import httpx
import torch
from sentence_transformers import SentenceTransformer

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import save_results
from linguafluid.embedder.models import resolve_model
from linguafluid.local import local_embedder

GOAL = "The state is at angle = 0.00, theta_dot = 0.00"
_counter = itertools.count()
_lock = threading.Lock()


def fresh_descriptions(n: int) -> list[str]:
    """Pendulum-style sentences never seen before (each carries a unique pair of numbers)."""
    with _lock:
        ids = [next(_counter) for _ in range(n)]
    return [f"The state is at angle = {(i % 628) / 100 - 3.14:.2f}, theta_dot = {i / 100 - 80:.2f}" for i in ids]


def timed_loop(seconds: float, step) -> tuple[int, float]:
    done, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds:
        done += step()
    return done, elapsed


def raw_encode_rate(model_name: str, seconds: float) -> float:
    """(a): plain sentence-transformers, fp32, batch 64, in this process (freed before the service starts)."""
    model = SentenceTransformer(resolve_model(model_name), device="cpu")
    model.encode(fresh_descriptions(64), batch_size=64)
    count, elapsed = timed_loop(seconds, lambda: len(model.encode(fresh_descriptions(64), batch_size=64)))
    return count / elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--model", default="all-mpnet-base-v2")
    parser.add_argument("--seconds", type=float, default=10.0, help="time per measurement")
    parser.add_argument("--no-compile", action="store_true", help="serve without torch.compile (eager bf16)")
    parser.add_argument("--json", type=Path, default=Path("bench/results/embedder.json"))
    args = parser.parse_args()
    results: dict[str, float] = {}

    mode = "eager bf16" if args.no_compile else "torch.compile + bf16"
    cpu = platform.processor() or platform.machine()
    print(f"model {args.model}, service {mode}, {torch.get_num_threads()} threads, {cpu}")
    results["a_raw_fp32_b64_sentences_per_s"] = raw_encode_rate(args.model, args.seconds)
    print(f"(a) raw encode fp32, batch 64:           {results['a_raw_fp32_b64_sentences_per_s']:10.1f} sentences/s")

    service_settings = {"max_batch": "64", "compile": "false" if args.no_compile else "true"}
    with local_embedder(args.model, **service_settings) as url, httpx.Client(base_url=url, timeout=60) as client:
        client.post("/reward", json={"goal": GOAL, "descriptions": fresh_descriptions(64)})

        def uncached_64() -> int:
            answer = client.post("/reward", json={"goal": GOAL, "descriptions": fresh_descriptions(64)}).json()
            assert not any(answer["cached"]), "(b) must measure uncached work"
            return len(answer["rewards"])

        count, elapsed = timed_loop(args.seconds, uncached_64)
        results["b_service_uncached_b64_rewards_per_s"] = count / elapsed

        warm = fresh_descriptions(256)
        client.post("/reward", json={"goal": GOAL, "descriptions": warm})

        def cached_256() -> int:
            answer = client.post("/reward", json={"goal": GOAL, "descriptions": warm}).json()
            return len(answer["rewards"])

        count, elapsed = timed_loop(args.seconds, cached_256)
        results["c_service_cached_b256_rewards_per_s"] = count / elapsed

        latencies = []
        for i in range(2000):
            start = time.perf_counter()
            client.post("/reward", json={"goal": GOAL, "descriptions": [warm[i % 256]]})
            latencies.append(time.perf_counter() - start)
        quantiles = statistics.quantiles(latencies[100:], n=100)
        results["d_single_cached_p50_ms"] = quantiles[49] * 1000
        results["d_single_cached_p99_ms"] = quantiles[98] * 1000

        served = [0] * 8
        stop = threading.Event()

        def client_loop(slot: int) -> None:
            with httpx.Client(base_url=url, timeout=60) as own:
                while not stop.is_set():
                    own.post("/reward", json={"goal": GOAL, "descriptions": fresh_descriptions(1)})
                    served[slot] += 1

        threads = [threading.Thread(target=client_loop, args=(i,)) for i in range(8)]
        start = time.perf_counter()
        for thread in threads:
            thread.start()
        time.sleep(args.seconds)
        stop.set()
        for thread in threads:
            thread.join()
        results["e_8_clients_single_uncached_rewards_per_s"] = sum(served) / (time.perf_counter() - start)
        batch_metrics = [
            line for line in client.get("/metrics").text.splitlines() if line.startswith("lf_embedder_batch_size_")
        ]

    base = results["a_raw_fp32_b64_sentences_per_s"]
    print(
        f"(b) service uncached, 64/request:        {results['b_service_uncached_b64_rewards_per_s']:10.1f} rewards/s"
        f"   {results['b_service_uncached_b64_rewards_per_s'] / base:5.2f}x (a)   target >= 3.5x"
    )
    print(
        f"(c) service cached, 256/request:         {results['c_service_cached_b256_rewards_per_s']:10.0f} rewards/s"
        f"   {results['c_service_cached_b256_rewards_per_s'] / base:5.0f}x (a)   target >= 50,000/s"
    )
    print(
        f"(d) single cached request latency:       p50 {results['d_single_cached_p50_ms']:.2f} ms, "
        f"p99 {results['d_single_cached_p99_ms']:.2f} ms   target p50 <= 1.5 ms"
    )
    print(
        f"(e) 8 clients, single uncached:          {results['e_8_clients_single_uncached_rewards_per_s']:10.1f}"
        f" rewards/s   {results['e_8_clients_single_uncached_rewards_per_s'] / base:5.2f}x (a)"
    )
    count_line = next((line for line in batch_metrics if "_count" in line), "")
    sum_line = next((line for line in batch_metrics if "_sum" in line), "")
    if count_line and sum_line:
        mean_batch = float(sum_line.split()[-1]) / max(float(count_line.split()[-1]), 1)
        print(f"    mean texts per forward pass over the run: {mean_batch:.1f}")
    save_results(args.json, model=args.model, compile=not args.no_compile, **results)
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
