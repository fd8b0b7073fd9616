"""The embedder client fails loudly within a bounded time; it never invents a reward."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest
from linguafluid.client import EmbedderUnavailableError, RewardClient, RewardRequestError
from linguafluid.local import free_port


def test_no_embedder_means_a_clear_error_after_the_retry_budget() -> None:
    client = RewardClient(f"http://127.0.0.1:{free_port()}", retry_for_s=1.0, timeout_s=0.5)
    start = time.monotonic()
    with pytest.raises(EmbedderUnavailableError, match="unavailable for 1s"):
        client.rewards("goal", ["a state"])
    assert 0.5 < time.monotonic() - start < 5


@pytest.fixture
def slow_server() -> Iterator[str]:
    """An HTTP server that takes every request and answers only after 2 s, as an embedder busy with a big batch."""

    class Slow(BaseHTTPRequestHandler):
        def do_POST(self) -> None:
            time.sleep(2.0)
            self.send_response(200)
            self.end_headers()

        def log_message(self, *_: object) -> None:
            pass

    server = ThreadingHTTPServer(("127.0.0.1", 0), Slow)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()


def test_an_embedder_too_slow_for_the_timeout_is_named_as_such(slow_server: str) -> None:
    client = RewardClient(slow_server, retry_for_s=1.0, timeout_s=0.3)
    with pytest.raises(EmbedderUnavailableError, match=r"no answer within 0.3s.*longer timeout_s") as raised:
        client.rewards("goal", ["a state"])
    assert "is it running" not in str(raised.value)  # it is: the advice is a longer timeout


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
