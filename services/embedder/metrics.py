"""Prometheus metrics of one embedder app (own registry, so several apps can live in one process, as in tests)."""

from __future__ import annotations

from prometheus_client import CollectorRegistry, Counter, Gauge, Histogram


class EmbedderMetrics:
    def __init__(self) -> None:
        self.registry = CollectorRegistry()
        self.requests = Counter(
            "lf_embedder_requests", "HTTP requests served", ["path", "status"], registry=self.registry
        )
        self.latency = Histogram(
            "lf_embedder_request_latency_seconds",
            "HTTP request latency",
            ["path"],
            buckets=(0.0005, 0.001, 0.002, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10),
            registry=self.registry,
        )
        self.batch_size = Histogram(
            "lf_embedder_batch_size",
            "texts per forward pass",
            ["model"],
            buckets=(1, 2, 4, 8, 16, 32, 64, 128, 256),
            registry=self.registry,
        )
        self.cache_hits = Counter(
            "lf_embedder_cache_hits", "texts served from a cache", ["model", "tier"], registry=self.registry
        )
        self.cache_misses = Counter(
            "lf_embedder_cache_misses", "texts that needed a forward pass", ["model"], registry=self.registry
        )
        self.abandoned = Counter(
            "lf_embedder_texts_abandoned",
            "waiting texts dropped unencoded: every request that asked for them had hung up",
            ["model"],
            registry=self.registry,
        )
        self.queue_depth = Gauge(
            "lf_embedder_queue_depth", "texts waiting for the encoder", ["model"], registry=self.registry
        )
        self.store_failures = Counter(
            "lf_embedder_store_failures",
            "disk store reads or writes that failed",
            ["operation"],
            registry=self.registry,
        )
        self.cache_entries = Gauge(
            "lf_embedder_cache_entries", "vectors in the in-memory cache", ["model"], registry=self.registry
        )
