"""A loaded model as the service uses it: memory cache, then the batcher (disk store, then forward pass)."""

from __future__ import annotations

import logging
import sqlite3
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import cast

import numpy as np
from linguafluid.embedder.batching import MicroBatcher
from linguafluid.embedder.budget import TextBudget
from linguafluid.embedder.cache import EmbeddingLRU, PersistentEmbeddingStore, StoreHealth
from linguafluid.embedder.callers import ANONYMOUS, SeenTexts
from linguafluid.embedder.encoder import SentenceEncoder
from linguafluid.embedder.metrics import EmbedderMetrics

log = logging.getLogger("linguafluid.embedder")


@dataclass(frozen=True)
class _Computed:
    vector: np.ndarray
    from_disk: bool


class ModelRuntime:
    def __init__(
        self,
        encoder: SentenceEncoder,
        *,
        lru: EmbeddingLRU,
        store: PersistentEmbeddingStore | None,
        store_health: StoreHealth,
        metrics: EmbedderMetrics,
        executor: Executor,
        max_batch: int,
        max_batch_chars: int,
        max_wait_s: float,
        max_queue: int,
        max_queue_per_client: int | None = None,
        budget: TextBudget | None = None,
    ) -> None:
        self.encoder = encoder
        self.name = encoder.info.name
        self.cache_key = f"{encoder.info.name}@{encoder.info.dtype}"
        self._lru = lru
        self._store = store
        self._store_health = store_health
        self._metrics = metrics
        self._seen = SeenTexts()
        self._budget = budget  # shared by every model: a client's texts a second, whichever model encodes them
        self.batcher: MicroBatcher[_Computed] = MicroBatcher(
            self._compute,
            executor=executor,
            max_batch=max_batch,
            max_batch_chars=max_batch_chars,
            max_wait_s=max_wait_s,
            max_queue=max_queue,
            max_queue_per_client=max_queue_per_client,
            on_abandoned=lambda texts: metrics.abandoned.labels(self.name).inc(texts),
        )

    @property
    def dim(self) -> int:
        return self.encoder.info.dim

    @property
    def precision(self) -> str:
        """fp32 or bf16: what computes this model's vectors (compiled or not)."""
        return self.encoder.info.dtype.split("+")[0]

    async def embed(self, texts: list[str], client: str = ANONYMOUS) -> tuple[np.ndarray, list[bool]]:
        """Unit vectors for `texts` (one row each) and, per text, whether it came from a cache and `client` had
        asked for it before: a flag says nothing about other clients' requests. Clients take turns at the encoder,
        and each pays for the texts it sends it from its budget (BudgetExceededError beyond)."""
        vectors: list[np.ndarray | None] = [self._lru.get(self.cache_key, text) for text in texts]
        cached = [vector is not None for vector in vectors]
        missing = [text for text, vector in zip(texts, vectors, strict=True) if vector is None]
        hits = len(texts) - len(missing)
        if hits:
            self._metrics.cache_hits.labels(self.name, "memory").inc(hits)
        if missing:
            if self._budget is not None:
                self._budget.charge(client, len(set(missing)))
            self._metrics.queue_depth.labels(self.name).set(self.batcher.depth + len(missing))
            computed = dict(zip(missing, await self.batcher.submit(missing, client), strict=True))
            self._metrics.queue_depth.labels(self.name).set(self.batcher.depth)
            for index, text in enumerate(texts):
                if vectors[index] is None:
                    result = computed[text]
                    vectors[index] = result.vector
                    cached[index] = result.from_disk
                    self._lru.put(self.cache_key, text, result.vector)
            self._metrics.cache_entries.labels(self.name).set(len(self._lru))
        asked_before = self._seen.mark(client, texts)
        return np.stack(cast(list[np.ndarray], vectors)), [c and b for c, b in zip(cached, asked_before, strict=True)]

    def _compute(self, texts: list[str]) -> list[_Computed]:
        """Runs in the encoder thread: disk store first, then one forward pass for what is left. A store that fails
        (a full disk, a broken file) is logged and counted, and the vectors are served all the same."""
        from_disk = self._read_store(texts)
        todo = [text for text in texts if text not in from_disk]
        if from_disk:
            self._metrics.cache_hits.labels(self.name, "disk").inc(len(from_disk))
        fresh: dict[str, np.ndarray] = {}
        if todo:
            self._metrics.cache_misses.labels(self.name).inc(len(todo))
            self._metrics.batch_size.labels(self.name).observe(len(todo))
            fresh = dict(zip(todo, self.encoder.encode(todo), strict=True))
            self._write_store(list(fresh.items()))
        return [
            _Computed(from_disk[text], True) if text in from_disk else _Computed(fresh[text], False) for text in texts
        ]

    def _read_store(self, texts: list[str]) -> dict[str, np.ndarray]:
        if self._store is None:
            return {}
        try:
            return self._store.get_many(self.cache_key, texts, self.dim)
        except sqlite3.Error as error:
            self._store_failed("read", error)
            return {}

    def _write_store(self, items: list[tuple[str, np.ndarray]]) -> None:
        if self._store is None:
            return
        try:
            self._store.put_many(self.cache_key, items)
        except sqlite3.Error as error:
            self._store_failed("write", error)
        else:
            self._store_health.wrote()

    def _store_failed(self, operation: str, error: sqlite3.Error) -> None:
        log.error("embedding store %s failed (%s: %s); serving without it", operation, type(error).__name__, error)
        self._metrics.store_failures.labels(operation).inc()
        self._store_health.failed(operation, error)
