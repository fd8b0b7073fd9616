"""The embedder as users run it: `python -m linguafluid.embedder`, real uvicorn, real HTTP, a real restart."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx
from linguafluid.local import free_port

from tests.conftest import wait_until

GOAL = "The state is at angle = 0.00, theta_dot = 0.00"


@contextmanager
def embedder_process(cache_dir: Path, port: int) -> Iterator[str]:
    env = {
        **os.environ,
        "LF_EMBEDDER_MODELS": "all-MiniLM-L6-v2",
        "LF_EMBEDDER_PORT": str(port),
        "LF_EMBEDDER_HOST": "127.0.0.1",
        "LF_EMBEDDER_CACHE_DIR": str(cache_dir),
    }
    process = subprocess.Popen(
        [sys.executable, "-m", "linguafluid.embedder"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    url = f"http://127.0.0.1:{port}"

    def ready() -> bool:
        assert process.poll() is None, process.stderr.read().decode() if process.stderr else "exited"
        try:
            return httpx.get(f"{url}/ready", timeout=1).status_code == 200
        except httpx.HTTPError:
            return False

    try:
        wait_until(ready, 120, "the embedder process to become ready")
        yield url
    finally:
        process.send_signal(signal.SIGTERM)
        _, log = process.communicate(timeout=30)
        # uvicorn shuts down gracefully, then re-raises SIGTERM so the exit status tells how it ended
        assert process.returncode in (0, -signal.SIGTERM)
        assert b"Application shutdown complete" in log


def test_rewards_over_http_and_warm_start_after_restart(tmp_path: Path) -> None:
    descriptions = [f"The state is at angle = {a / 10:.2f}, theta_dot = 1.00" for a in range(-5, 6)]
    port = free_port()
    with embedder_process(tmp_path, port) as url:
        first = httpx.post(f"{url}/reward", json={"goal": GOAL, "descriptions": descriptions}).json()
        assert first["cached"] == [False] * len(descriptions)
    with embedder_process(tmp_path, port) as url:
        second = httpx.post(f"{url}/reward", json={"goal": GOAL, "descriptions": descriptions}).json()
        metrics = httpx.get(f"{url}/metrics").text
    assert second["cached"] == [True] * len(descriptions)  # served from the disk store
    assert second["rewards"] == first["rewards"]  # the same vectors: bit-identical rewards
    assert 'tier="disk"' in metrics
