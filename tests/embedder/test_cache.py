"""Embedding caches: byte-bounded LRU and the crash-safe persistent store."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from linguafluid.embedder.cache import EmbeddingLRU, PersistentEmbeddingStore


def vector(seed: int, dim: int = 8) -> np.ndarray:
    return np.random.default_rng(seed).standard_normal(dim).astype(np.float32)


def test_lru_stays_within_its_byte_budget_and_evicts_least_recent() -> None:
    probe = EmbeddingLRU(10**9)
    probe.put("m", "t0", vector(0))
    per_entry = probe.nbytes
    lru = EmbeddingLRU(per_entry * 3 + per_entry // 2)
    for i in range(3):
        lru.put("m", f"t{i}", vector(i))
    assert lru.get("m", "t0") is not None  # t0 is now the most recent
    lru.put("m", "t3", vector(3))
    assert len(lru) == 3 and lru.nbytes <= lru.max_bytes
    assert lru.get("m", "t1") is None  # least recently used went first
    assert all(lru.get("m", t) is not None for t in ("t0", "t2", "t3"))


def test_lru_keys_by_model() -> None:
    lru = EmbeddingLRU(10**6)
    lru.put("a@fp32", "same text", vector(1))
    assert lru.get("a@bf16", "same text") is None
    np.testing.assert_array_equal(lru.get("a@fp32", "same text"), vector(1))


def test_zero_budget_caches_nothing() -> None:
    lru = EmbeddingLRU(0)
    lru.put("m", "t", vector(0))
    assert lru.get("m", "t") is None and len(lru) == 0


def test_store_round_trip_and_reopen(tmp_path: Path) -> None:
    store = PersistentEmbeddingStore(tmp_path)
    store.put_many("m@fp32", [(f"text {i}", vector(i)) for i in range(700)])
    store.close()
    reopened = PersistentEmbeddingStore(tmp_path)
    texts = [f"text {i}" for i in range(0, 700, 3)] + ["absent"]
    found = reopened.get_many("m@fp32", texts, dim=8)
    assert set(found) == set(texts[:-1])
    np.testing.assert_array_equal(found["text 699"], vector(699))
    assert reopened.get_many("other@fp32", texts, dim=8) == {}
    assert reopened.get_many("m@fp32", texts, dim=16) == {}  # wrong dimension is never served


def test_store_survives_kill_9_mid_write(tmp_path: Path) -> None:
    writer = textwrap.dedent(
        f"""
        import numpy as np
        from pathlib import Path
        from linguafluid.embedder.cache import PersistentEmbeddingStore
        store = PersistentEmbeddingStore(Path({str(tmp_path)!r}))
        batch = 0
        print("writing", flush=True)
        while True:
            rows = [(f"b{{batch}}-{{i}}", np.full(64, batch, np.float32)) for i in range(200)]
            store.put_many("m", rows)
            batch += 1
        """
    )
    process = subprocess.Popen([sys.executable, "-c", writer], stdout=subprocess.PIPE, text=True)
    assert process.stdout is not None and process.stdout.readline().strip() == "writing"
    time.sleep(1.0)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    store = PersistentEmbeddingStore(tmp_path)
    count = store.count("m")
    assert count > 0 and count % 200 == 0  # whole batches only
    last = count // 200 - 1
    found = store.get_many("m", [f"b{last}-{i}" for i in range(200)], dim=64)
    assert len(found) == 200 and all(np.all(v == last) for v in found.values())


def test_store_is_bounded_and_evicts_the_least_recently_used(tmp_path: Path) -> None:
    entry = 8 * 4 + len("text 000")  # vector bytes + text characters, as the store counts them
    store = PersistentEmbeddingStore(tmp_path, max_bytes=100 * entry)
    store.put_many("m", [(f"text {i:03d}", vector(i)) for i in range(60)])
    assert store.get_many("m", ["text 000"], dim=8)  # read: now the most recently used
    store.put_many("m", [(f"text {i:03d}", vector(i)) for i in range(60, 120)])
    assert store.nbytes <= 100 * entry and store.count("m") <= 100
    assert "text 000" in store.get_many("m", ["text 000"], dim=8)  # recently read: kept
    assert store.get_many("m", ["text 001", "text 002"], dim=8) == {}  # oldest unread: evicted
    assert len(store.get_many("m", [f"text {i:03d}" for i in range(100, 120)], dim=8)) == 20
    store.close()
    assert PersistentEmbeddingStore(tmp_path, max_bytes=100 * entry).nbytes == store.nbytes  # counted on reopen


def test_a_failed_write_is_rolled_back_and_the_store_keeps_working(tmp_path: Path) -> None:
    store = PersistentEmbeddingStore(tmp_path)
    store.put_many("m", [("kept", vector(1))])
    with pytest.raises(sqlite3.Error):
        store.put_many("m", [("bad", vector(2)), (["not", "a text"], vector(3))])
    assert store.get_many("m", ["bad"], dim=8) == {}  # nothing of the failed batch was committed
    store.put_many("m", [("after", vector(3))])  # and the next write goes through
    assert set(store.get_many("m", ["kept", "after"], dim=8)) == {"kept", "after"}
