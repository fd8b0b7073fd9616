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
from pathlib import Path


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def stop_process(process: subprocess.Popen[bytes], grace_s: float) -> None:
    """SIGTERM, and SIGKILL where the process has not exited after `grace_s` seconds; waits for it either way."""
    if process.poll() is not None:
        return
    process.terminate()
    try:
        process.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


def _ready(url: str) -> bool:
    try:
        with urllib.request.urlopen(f"{url}/ready", timeout=1) as response:
            return response.status == 200
    except (urllib.error.URLError, OSError):
        return False


class EmbedderProcess:
    """One `python -m linguafluid.embedder` child on a loopback port that stays the same across restarts, so a
    client keeps its URL while the service is killed and started again (the fault tests do exactly that).
    settings: other LF_EMBEDDER_* variables, e.g. compile="true"; log: a file for the service's stderr."""

    def __init__(self, models: str, *, port: int | None = None, log: Path | None = None, **settings: str) -> None:
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.log = log
        self.env = {
            **os.environ,
            "LF_EMBEDDER_MODELS": models,
            "LF_EMBEDDER_HOST": "127.0.0.1",
            "LF_EMBEDDER_PORT": str(self.port),
            **{f"LF_EMBEDDER_{key.upper()}": value for key, value in settings.items()},
        }
        self.process: subprocess.Popen[bytes] | None = None

    @property
    def pid(self) -> int:
        assert self.process is not None, "not started"
        return self.process.pid

    def start(self, timeout: float = 300.0) -> str:
        """Start the service and return its URL once /ready answers 200."""
        log = self.log.open("ab") if self.log else None
        try:
            command = [sys.executable, "-m", "linguafluid.embedder"]
            self.process = subprocess.Popen(command, env=self.env, stderr=log or subprocess.DEVNULL)
        finally:
            if log is not None:
                log.close()  # the child holds its own descriptor
        deadline = time.monotonic() + timeout
        while not _ready(self.url):
            if self.process.poll() is not None:
                raise RuntimeError(f"the embedder exited with status {self.process.returncode}")
            if time.monotonic() > deadline:
                self.kill()
                raise RuntimeError(f"the embedder did not become ready in {timeout:.0f} s")
            time.sleep(0.2)
        return self.url

    def kill(self) -> None:
        """SIGKILL: no shutdown handlers run, as when a container is OOM-killed."""
        if self.process is not None and self.process.poll() is None:
            self.process.kill()
            self.process.wait(timeout=60)

    def stop(self) -> int | None:
        """SIGTERM (a graceful shutdown); returns the exit status."""
        if self.process is None:
            return None
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            self.process.wait(timeout=60)
        return self.process.returncode


@contextmanager
def local_embedder(models: str, *, timeout: float = 300.0, **settings: str) -> Iterator[str]:
    """`python -m linguafluid.embedder` serving `models` on a free loopback port; yields its URL once /ready answers
    200 and stops it (SIGTERM) afterwards. settings: other LF_EMBEDDER_* variables, e.g. compile="true"."""
    service = EmbedderProcess(models, port=None, log=None, **settings)
    try:
        yield service.start(timeout)
    finally:
        service.stop()
