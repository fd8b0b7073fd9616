"""Start a LinguaFluid service as a child process for a benchmark, and stop it afterwards."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager

import httpx


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


@contextmanager
def embedder_service(models: str, **settings: str) -> Iterator[str]:
    """`python -m linguafluid.embedder` on a free loopback port; yields its URL once /ready answers 200."""
    port = free_port()
    env = {**os.environ, "LF_EMBEDDER_MODELS": models, "LF_EMBEDDER_HOST": "127.0.0.1", "LF_EMBEDDER_PORT": str(port)}
    env.update({f"LF_EMBEDDER_{key.upper()}": value for key, value in settings.items()})
    process = subprocess.Popen([sys.executable, "-m", "linguafluid.embedder"], env=env, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 300
        while True:
            if process.poll() is not None:
                raise RuntimeError(f"the embedder exited with status {process.returncode}")
            try:
                if httpx.get(f"{url}/ready", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError("the embedder did not become ready in 300 s")
            time.sleep(0.2)
        yield url
    finally:
        process.send_signal(signal.SIGTERM)
        process.wait(timeout=60)
