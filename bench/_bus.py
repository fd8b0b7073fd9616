"""A Zenoh router and its processes for a benchmark, locked as `make run` locks it: fresh credentials, the router
admitting only their passwords and enforcing each role's access control. Workers and echoes join as workers, this
process (and its probes) as a trainer.

A process can run another revision's code (`bench/_revision.py`): `spawn(..., pythonpath=...)`.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from linguafluid.bus.credentials import write_credentials
from linguafluid.local import free_port

_credentials: list[Path] = []  # the credentials of the router running now


def role_env(role: str, pythonpath: str | None = None) -> dict[str, str]:
    """The environment of a process of `role` (worker, trainer) on the running router's bus, one thread."""
    if not _credentials:
        raise RuntimeError("no bench router is running: use `with router():`")
    env = {**os.environ, "LF_ZENOH_CONFIG": str(_credentials[-1] / f"{role}.json5"), "LF_ZENOH_USERS_FILE": ""}
    env["OMP_NUM_THREADS"] = "1"
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    return env


def spawn(
    *argv: str, stdout: int = subprocess.DEVNULL, role: str = "worker", pythonpath: str | None = None
) -> subprocess.Popen[bytes]:
    """`python *argv` on the bench's bus in `role` (a worker, an echo), one thread."""
    return subprocess.Popen(
        [sys.executable, *argv], env=role_env(role, pythonpath), stdout=stdout, stderr=subprocess.DEVNULL
    )


@contextmanager
def router() -> Iterator[tuple[str, list[subprocess.Popen[bytes]]]]:
    """(its endpoint, the processes to stop with it): a locked router on a free loopback port. This process's own
    sessions join as a trainer. Whatever is appended to the list is terminated on the way out."""
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    with tempfile.TemporaryDirectory() as scratch:
        credentials = write_credentials(Path(scratch) / "credentials")
        _credentials.append(credentials)
        saved = {name: os.environ.get(name) for name in ("LF_ZENOH_CONFIG", "LF_ZENOH_USERS_FILE")}
        router_env = {**os.environ, "LF_ZENOH_CONFIG": "", "LF_ZENOH_USERS_FILE": str(credentials / "users.txt")}
        processes = [
            subprocess.Popen(
                [sys.executable, "-m", "linguafluid.bus.router", "--listen", endpoint],
                env=router_env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        ]
        os.environ.update({"LF_ZENOH_CONFIG": str(credentials / "trainer.json5"), "LF_ZENOH_USERS_FILE": ""})
        time.sleep(1.0)
        try:
            yield endpoint, processes
        finally:
            for process in processes:
                process.terminate()
                process.wait(timeout=20)
            _credentials.pop()
            for name, value in saved.items():
                if value is None:
                    os.environ.pop(name, None)
                else:
                    os.environ[name] = value
