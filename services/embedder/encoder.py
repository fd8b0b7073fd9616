"""One sentence-transformers model behind a small, thread-confined interface: texts in, unit vectors out.

bf16 on CPUs with AMX/AVX512-BF16: the Linear layers' weights are stored in bf16 and the forward pass runs under
autocast, so no weight is re-cast on each call (about 1.2x over plain autocast at batch 64 and 2x at batch 1 here);
LayerNorm and embeddings keep fp32 weights, and outputs are normalised in fp32.

`compile=True` runs the transformer's `forward` through torch.compile (inductor, freezing, dynamic shapes): about
1.3x more on top of bf16 here, for minutes of compilation at start-up (176 s on 2 cores, even with inductor's disk
cache warm from an earlier start). The module itself cannot be compiled, since sentence-transformers calls
`forward` directly. Batch size 1 is a shape of its own to the compiler, so both it and a larger batch are warmed
before the model serves.
"""

from __future__ import annotations

import logging
from functools import cache
from pathlib import Path
from typing import cast

import numpy as np
import torch
from linguafluid.embedder.models import split_revision
from linguafluid.embedder.settings import Precision
from linguafluid.proto.rest import EncoderInfo
from sentence_transformers import SentenceTransformer

log = logging.getLogger("linguafluid.embedder")


@cache
def cpu_has_fast_bf16() -> bool:
    try:
        flags = Path("/proc/cpuinfo").read_text()
    except OSError:
        return False
    return "amx_bf16" in flags or "avx512_bf16" in flags


def choose_device(requested: str) -> str:
    if requested != "auto":
        return requested
    return "cuda" if torch.cuda.is_available() else "cpu"


def choose_precision(requested: Precision, device: str) -> str:
    if requested == "bf16" and device == "cpu" and not cpu_has_fast_bf16():
        log.warning(
            "precision bf16 on a CPU without AMX or AVX512-BF16: emulated, and slower than fp32 (auto picks fp32 here)"
        )
    if requested != "auto":
        return requested
    return "bf16" if device.startswith("cuda") or cpu_has_fast_bf16() else "fp32"


class SentenceEncoder:
    """Encodes texts with one model. Not thread-safe: the service calls it from one worker thread."""

    def __init__(
        self, name: str, source: str, *, device: str = "auto", precision: Precision = "auto", compile: bool = False
    ) -> None:
        self.device = choose_device(device)
        self.precision = choose_precision(precision, self.device)
        location, revision = split_revision(source)  # a hub id comes pinned to a commit
        self.model = SentenceTransformer(location, device=self.device, revision=revision)
        self.model.eval()
        if self.precision == "bf16":
            for module in self.model.modules():
                if isinstance(module, torch.nn.Linear):
                    module.to(torch.bfloat16)
        if compile:
            import torch._inductor.config as inductor_config

            inductor_config.freezing = True
            transformer = cast(torch.nn.Module, self.model[0].auto_model)  # (the Hugging Face model inside)
            transformer.forward = torch.compile(transformer.forward, dynamic=True)
            for warmup in (["warm-up"], ["warm-up", "a second, longer warm-up sentence"]):
                self.encode(warmup)
        dim = self.model.get_embedding_dimension()
        if dim is None:
            raise ValueError(f"model {source!r} does not report an embedding dimension")
        if self.model.max_seq_length is None:
            raise ValueError(f"model {source!r} does not report its longest input in tokens")
        self.info = EncoderInfo(
            name=name,
            source=source,
            dim=int(dim),
            dtype=self.precision + ("+compiled" if compile else ""),
            device=self.device,
            max_tokens=int(self.model.max_seq_length),
        )

    def encode(self, texts: list[str]) -> np.ndarray:
        """(len(texts), dim) float32, rows of unit norm."""
        device_type = "cuda" if self.device.startswith("cuda") else "cpu"
        with (
            torch.inference_mode(),
            torch.autocast(device_type, torch.bfloat16, enabled=self.precision == "bf16"),
        ):
            vectors = self.model.encode(
                texts, batch_size=max(len(texts), 1), convert_to_tensor=True, show_progress_bar=False
            )
        vectors = vectors.float()
        vectors = torch.nn.functional.normalize(vectors, dim=1)
        return vectors.cpu().numpy()

    def count_tokens(self, texts: list[str]) -> int:
        """Tokens the model sees (after truncation), for OpenAI-style usage reports."""
        encoded = self.model.tokenizer(texts, truncation=True, max_length=self.info.max_tokens)
        return sum(len(ids) for ids in encoded["input_ids"])
