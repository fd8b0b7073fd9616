"""LinguaFluid services as child processes on loopback: for scripts, notebooks, the benchmarks and the tests."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def _ready(url: str) -> bool:
    try:
        with urllib.request.urlopen(f"{url}/ready", timeout=1) as response:
            return response.status == 200
    except (urllib.error.URLError, OSError):
        return False


@contextmanager
def local_embedder(models: str, *, timeout: float = 300.0, **settings: str) -> Iterator[str]:
    """`python -m linguafluid.embedder` serving `models` on a free loopback port; yields its URL once /ready answers
    200 and stops it (SIGTERM) afterwards. settings: other LF_EMBEDDER_* variables, e.g. compile="true"."""
    port = free_port()
    env = {**os.environ, "LF_EMBEDDER_MODELS": models, "LF_EMBEDDER_HOST": "127.0.0.1", "LF_EMBEDDER_PORT": str(port)}
    env.update({f"LF_EMBEDDER_{key.upper()}": value for key, value in settings.items()})
    process = subprocess.Popen([sys.executable, "-m", "linguafluid.embedder"], env=env, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + timeout
        while not _ready(url):
            if process.poll() is not None:
                raise RuntimeError(f"the embedder exited with status {process.returncode}")
            if time.monotonic() > deadline:
                raise RuntimeError(f"the embedder did not become ready in {timeout:.0f} s")
            time.sleep(0.2)
        yield url
    finally:
        process.send_signal(signal.SIGTERM)
        process.wait(timeout=60)
