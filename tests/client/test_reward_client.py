"""The embedder client fails loudly within a bounded time; it never invents a reward."""

from __future__ import annotations

import time

import pytest
from linguafluid.client import EmbedderUnavailableError, RewardClient, RewardRequestError
from linguafluid.local import free_port


def test_no_embedder_means_a_clear_error_after_the_retry_budget() -> None:
    client = RewardClient(f"http://127.0.0.1:{free_port()}", retry_for_s=1.0, timeout_s=0.5)
    start = time.monotonic()
    with pytest.raises(EmbedderUnavailableError, match="unavailable for 1s"):
        client.rewards("goal", ["a state"])
    assert 0.5 < time.monotonic() - start < 5


def test_refused_request_raises_at_once(embedder_url: str) -> None:
    client = RewardClient(embedder_url, model="no-such-model", retry_for_s=30)
    start = time.monotonic()
    with pytest.raises(RewardRequestError, match="404"):
        client.rewards("goal", ["a state"])
    assert time.monotonic() - start < 5


def test_rewards_from_the_real_service(embedder_url: str) -> None:
    client = RewardClient(embedder_url)
    rewards = client.rewards(
        "The state is at angle = 0.00, theta_dot = 0.00",
        ["The state is at angle = 0.01, theta_dot = 0.00", "Level C L2 = 0.31"],
    )
    assert rewards.shape == (2,) and rewards[0] > rewards[1] and client.calls == 1
