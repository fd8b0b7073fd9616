"""What the app holds once started: the loaded models, readiness, and the shared encoder thread."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import torch
from linguafluid.embedder.budget import TextBudget
from linguafluid.embedder.cache import EmbeddingLRU, PersistentEmbeddingStore, StoreHealth
from linguafluid.embedder.encoder import SentenceEncoder
from linguafluid.embedder.metrics import EmbedderMetrics
from linguafluid.embedder.models import resolve_model
from linguafluid.embedder.runtime import ModelRuntime
from linguafluid.embedder.settings import EmbedderSettings
from linguafluid.embedder.specs import SpecRegistry

log = logging.getLogger("linguafluid.embedder")

EncoderFactory = Callable[[str, str, EmbedderSettings], SentenceEncoder]
WARMUP_TEXT = "A sentence to warm the model up."  # task-neutral: the service knows no task


def load_sentence_encoder(name: str, spec: str, settings: EmbedderSettings) -> SentenceEncoder:
    """The model a spec names (`models.resolve_model`: a provisioned known model, a folder, a pinned hub id)."""
    source = resolve_model(spec, settings.model_dir)
    return SentenceEncoder(name, source, device=settings.device, precision=settings.precision, compile=settings.compile)


class EmbedderState:
    def __init__(self, settings: EmbedderSettings, encoder_factory: EncoderFactory = load_sentence_encoder) -> None:
        self.settings = settings
        self.metrics = EmbedderMetrics()
        self.runtimes: dict[str, ModelRuntime] = {}
        self.default_model: str | None = None
        self.ready = False
        self.load_error: str | None = None
        # One encoder thread: on a CPU, concurrent forward passes only fight for the same cores.
        self.executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="encoder")
        self.lru = EmbeddingLRU(settings.cache_bytes)
        self.store_health = StoreHealth()
        self.store = (
            PersistentEmbeddingStore(settings.cache_dir, settings.disk_cache_bytes) if settings.cache_dir else None
        )
        self.budget = TextBudget(settings.client_texts_per_s, max(settings.client_texts_per_s, settings.max_texts))
        self.specs = SpecRegistry(settings.spec_directory(), settings.max_specs, settings.max_specs_per_client)
        self._encoder_factory = encoder_factory

    def load_encoders(self) -> list[SentenceEncoder]:
        """Runs in the encoder thread: loads every configured model and warms it with one forward pass."""
        if self.settings.threads:
            torch.set_num_threads(self.settings.threads)
        encoders = []
        for name, spec in self.settings.named_model_specs():
            log.info("loading model %s from %s", name, spec)
            if self.settings.compile:
                log.info(
                    "compiling %s with torch.compile: minutes on a small CPU (about 3 on 2 cores); "
                    "LF_EMBEDDER_COMPILE=false starts at once, about 1.3x slower per batch",
                    name,
                )
            started = time.perf_counter()
            encoder = self._encoder_factory(name, spec, self.settings)
            encoder.encode([WARMUP_TEXT])
            log.info("model %s ready in %.0f s", name, time.perf_counter() - started)
            encoders.append(encoder)
        return encoders

    def install(self, encoders: list[SentenceEncoder]) -> None:
        """Runs on the event loop: wraps each encoder in its runtime and starts its batcher."""
        for encoder in encoders:
            runtime = ModelRuntime(
                encoder,
                lru=self.lru,
                store=self.store,
                store_health=self.store_health,
                metrics=self.metrics,
                executor=self.executor,
                max_batch=self.settings.max_batch,
                max_batch_chars=self.settings.max_batch_chars,
                max_wait_s=self.settings.max_wait_ms / 1000,
                max_queue=self.settings.max_queue,
                max_queue_per_client=self.settings.max_queue_per_client,
                budget=self.budget,
            )
            runtime.batcher.start()
            self.runtimes[runtime.name] = runtime
        self.default_model = encoders[0].info.name if encoders else None
        self.ready = True
        log.info("embedder ready: %s", ", ".join(self.runtimes))

    async def close(self) -> None:
        for runtime in self.runtimes.values():
            await runtime.batcher.stop()
        self.executor.shutdown(wait=True, cancel_futures=True)
        if self.store is not None:
            self.store.close()
