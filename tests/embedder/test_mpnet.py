"""The paper's model, all-mpnet-base-v2: known similarities, and bf16 held to fp32; where bf16 is chosen."""

from __future__ import annotations

import logging

import numpy as np
import pytest
from linguafluid.embedder import encoder
from linguafluid.embedder.encoder import SentenceEncoder
from linguafluid.embedder.models import resolve_model
from linguafluid.spec import cosine_rewards
from scipy.stats import kendalltau

MPNET = "all-mpnet-base-v2"
GOAL = "The state is at angle = 0.00, theta_dot = 0.00"


def fixed_descriptions() -> list[str]:
    """A fixed spread of the paper's three kinds of state sentences."""
    rng = np.random.default_rng(2026)
    pendulum = [
        f"The state is at angle = {a:.2f}, theta_dot = {w:.2f}"
        for a, w in zip(rng.uniform(-np.pi, np.pi, 120), rng.uniform(-8, 8, 120), strict=True)
    ]
    levels = ["Level A", "Level B", "Level C", "Level D", "excellent", "good", "bad", "collapse"]
    burgers = [f"{levels[i % len(levels)]} L2 = {v:.2f}" for i, v in enumerate(rng.uniform(0, 1.5, 40))]
    drag = [f"Drag is moderate and affecting motion, C_P^2 = {v:.3f}" for v in rng.uniform(0.1, 0.2, 20)]
    return pendulum + burgers + drag


@pytest.fixture(scope="module")
def fp32() -> SentenceEncoder:
    return SentenceEncoder(MPNET, resolve_model(MPNET), device="cpu", precision="fp32")


def test_known_similarity(fp32: SentenceEncoder) -> None:
    vectors = fp32.encode(["That is a happy person", "That is a very happy person", "The stock market crashed"])
    rewards = cosine_rewards(vectors[0], vectors[1:])
    assert fp32.info.dim == 768
    assert rewards[0] > 0.9 and rewards[1] < 0.3


def test_bf16_holds_to_fp32(fp32: SentenceEncoder) -> None:
    bf16 = SentenceEncoder(MPNET, resolve_model(MPNET), device="cpu", precision="bf16")
    texts = fixed_descriptions()
    reference = cosine_rewards(fp32.encode([GOAL])[0], fp32.encode(texts))
    fast = cosine_rewards(bf16.encode([GOAL])[0], bf16.encode(texts))
    assert np.max(np.abs(fast - reference)) <= 2e-3
    tau = kendalltau(fast, reference).statistic
    assert tau >= 0.99, tau


@pytest.mark.parametrize("fast", [True, False], ids=["bf16 in hardware", "bf16 emulated"])
def test_auto_precision_is_bf16_only_where_the_hardware_has_it(
    fast: bool, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    monkeypatch.setattr(encoder, "cpu_has_fast_bf16", lambda: fast)
    assert encoder.choose_precision("auto", "cpu") == ("bf16" if fast else "fp32")
    assert encoder.choose_precision("auto", "cuda") == "bf16"
    with caplog.at_level(logging.WARNING, logger="linguafluid.embedder"):
        assert encoder.choose_precision("bf16", "cpu") == "bf16"  # asked for, so given
    assert ("emulated, and slower than fp32" in caplog.text) == (not fast)  # with a warning where it is emulated
