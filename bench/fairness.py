"""Fairness between clients of one embedder, a real service over HTTP: two heavy clients (API keys of their own,
each with `--connections` requests of 1,024 long texts in flight) and a light one asking 2 short rewards at a time.
Prints the light client's latency (p50, p95, max) and the texts the encoder ran a second meanwhile.

With `--against REV`, the same for the embedder of revision REV, the two variants in alternating rounds, each
round a fresh service process. A revision without LF_EMBEDDER_API_KEYS_FILE serves the three clients as one (they
share its single key), which is the old behaviour being measured: fairness per request only, batches unbounded in
characters.

    python bench/fairness.py [--model all-MiniLM-L6-v2] [--seconds 20] [--rounds 2] [--against REV]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import threading
import time
from contextlib import ExitStack
from pathlib import Path

import httpx
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import latency_ms, save_results
from _revision import revision
from linguafluid.local import free_port

HEAVY_KEYS, LIGHT_KEY = ("heavy-a", "heavy-b"), "light"
GOAL = "The pendulum is upright and still"
LONG = "fairly " * 270  # a heavy text's filler: about 1,950 characters, under the embedder's 2,000


def start_embedder(model: str, keys: Path, pythonpath: str | None, scratch: Path) -> tuple[subprocess.Popen, str]:
    port = free_port()
    env = {
        **os.environ,
        "LF_EMBEDDER_MODELS": model,
        "LF_EMBEDDER_PORT": str(port),
        "LF_EMBEDDER_SPEC_DIR": str(scratch / "specs"),
        "LF_EMBEDDER_API_KEY": HEAVY_KEYS[0],  # the one key an older revision knows
        "LF_EMBEDDER_API_KEYS_FILE": str(keys),
    }
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    process = subprocess.Popen([sys.executable, "-m", "linguafluid.embedder"], env=env, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:
        try:
            if httpx.get(f"{url}/ready", timeout=1).status_code == 200:
                return process, url
        except httpx.TransportError:
            pass
        time.sleep(0.5)
    process.kill()
    raise RuntimeError("the embedder did not become ready")


def encoded_texts(url: str, key: str) -> float:
    """Texts the service has run through its encoder so far (`lf_embedder_cache_misses`, every model)."""
    text = httpx.get(f"{url}/metrics", headers={"Authorization": f"Bearer {key}"}, timeout=10).text
    return sum(
        float(line.split()[-1]) for line in text.splitlines() if line.startswith("lf_embedder_cache_misses_total")
    )


def one_round(url: str, seconds: float, connections: int, shared_key: bool) -> dict[str, list[float] | float]:
    """The light client's round trips (s) while the heavy ones run, and the texts the encoder ran a second meanwhile
    (by the service's own counter: a heavy request takes longer than a round)."""
    stop = threading.Event()
    stamp = time.time_ns()

    def heavy(key: str, slot: int) -> None:
        token = HEAVY_KEYS[0] if shared_key else key
        with httpx.Client(base_url=url, timeout=600, headers={"Authorization": f"Bearer {token}"}) as http:
            batch = 0
            while not stop.is_set():
                texts = [f"{key} {slot} {stamp} {batch} {i}: the pendulum swings. " + LONG for i in range(1024)]
                try:
                    http.post("/embed", json={"texts": texts}).raise_for_status()
                except httpx.TransportError:  # the round is over and the service is gone
                    return
                batch += 1

    threads = [  # daemons: they are left behind, blocked on the service, until the caller kills it
        threading.Thread(target=heavy, args=(key, slot), daemon=True)
        for key in HEAVY_KEYS
        for slot in range(connections)
    ]
    for thread in threads:
        thread.start()
    time.sleep(2.0)  # the heavy requests are queued and in flight
    trips: list[float] = []
    light_key = HEAVY_KEYS[0] if shared_key else LIGHT_KEY
    encoded_before = encoded_texts(url, light_key)
    with httpx.Client(base_url=url, timeout=600, headers={"Authorization": f"Bearer {light_key}"}) as http:
        start = time.monotonic()
        while time.monotonic() - start < seconds:
            body = {"goal": GOAL, "descriptions": [f"{stamp} light {len(trips)} {side}" for side in "ab"]}
            tick = time.perf_counter()
            http.post("/reward", json=body).raise_for_status()
            trips.append(time.perf_counter() - tick)
    elapsed = time.monotonic() - start
    encoded = encoded_texts(url, light_key) - encoded_before
    stop.set()  # the heavy threads stop when their request ends: the caller kills the service
    return {"light": trips, "heavy_texts_per_s": encoded / elapsed}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", default="all-MiniLM-L6-v2")
    parser.add_argument("--seconds", type=float, default=20.0, help="the light client's asking time per round")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--connections", type=int, default=2, help="requests in flight per heavy client")
    parser.add_argument("--against", default=None, metavar="REV", help="also the embedder of this git revision")
    parser.add_argument("--json", type=Path, default=Path("bench/results/fairness.json"))
    args = parser.parse_args()
    with ExitStack() as stack:
        scratch = Path(stack.enter_context(tempfile.TemporaryDirectory()))
        keys = scratch / "keys.txt"
        keys.write_text("\n".join([*HEAVY_KEYS, LIGHT_KEY]) + "\n")
        variants = {"new": None} | ({"old": stack.enter_context(revision(args.against))} if args.against else {})
        light: dict[str, list[float]] = {name: [] for name in variants}
        rates: dict[str, list[float]] = {name: [] for name in variants}
        for _ in range(args.rounds):
            for name, pythonpath in variants.items():
                process, url = start_embedder(args.model, keys, pythonpath, scratch)
                try:
                    # an older revision knows one key only: every client shares it, as the stack's clients do
                    result = one_round(url, args.seconds, args.connections, shared_key=name == "old")
                finally:  # at once: a graceful stop would first finish the heavy requests in flight
                    process.kill()
                    process.wait(timeout=60)
                light[name] += result["light"]
                rates[name].append(result["heavy_texts_per_s"])
    print(f"{args.model}: 2 heavy clients x {args.connections} requests of 1,024 long texts, a light one asking 2:")
    record: dict[str, float] = {}
    for name in variants:
        stats = latency_ms(light[name])
        worst = max(light[name]) * 1000
        rate = float(np.mean(rates[name]))
        print(
            f"  {name}: light p50 {stats['p50_ms']:.0f} ms, p95 {stats['p95_ms']:.0f} ms, max {worst:.0f} ms "
            f"({len(light[name])} requests); encoder {rate:.0f} texts/s"
        )
        prefix = "" if name == "new" else f"{name}_"
        record |= {f"{prefix}light_p50_ms": stats["p50_ms"], f"{prefix}light_p95_ms": stats["p95_ms"]}
        record |= {f"{prefix}light_max_ms": worst, f"{prefix}heavy_texts_per_s": rate}
    if "old" in variants:
        print(
            f"  new / old: light p50 {record['light_p50_ms'] / record['old_light_p50_ms']:.2f}, "
            f"encoder texts/s {record['heavy_texts_per_s'] / record['old_heavy_texts_per_s']:.2f}"
        )
    save_results(args.json, model=args.model, against=args.against, **record)


if __name__ == "__main__":
    main()
