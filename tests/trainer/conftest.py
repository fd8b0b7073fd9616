"""A real embedder process (MiniLM) and real pendulum workers for the trainer's tests."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from collections.abc import Iterator

import httpx
import pytest

from tests.conftest import free_port, wait_until


@pytest.fixture(scope="session")
def embedder_url() -> Iterator[str]:
    port = free_port()
    env = {
        **os.environ,
        "LF_EMBEDDER_MODELS": "all-MiniLM-L6-v2",
        "LF_EMBEDDER_HOST": "127.0.0.1",
        "LF_EMBEDDER_PORT": str(port),
    }
    process = subprocess.Popen([sys.executable, "-m", "linguafluid.embedder"], env=env, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"

    def ready() -> bool:
        assert process.poll() is None, "the embedder exited"
        try:
            return httpx.get(f"{url}/ready", timeout=1).status_code == 200
        except httpx.HTTPError:
            return False

    wait_until(ready, 120, "the embedder")
    yield url
    process.send_signal(signal.SIGTERM)
    process.wait(timeout=30)
