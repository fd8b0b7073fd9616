"""A Zenoh router and its processes for a benchmark, on the open loopback bus: no credentials, since only the
bench's own processes join it."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager

from linguafluid.local import free_port

OPEN_BUS = {"LF_ZENOH_CONFIG": "", "LF_ZENOH_USERS_FILE": ""}


def spawn(*argv: str, stdout: int = subprocess.DEVNULL) -> subprocess.Popen[bytes]:
    """`python *argv` on the open bus, one thread (a worker, a router, an echo)."""
    env = {**os.environ, **OPEN_BUS, "OMP_NUM_THREADS": "1"}
    return subprocess.Popen([sys.executable, *argv], env=env, stdout=stdout, stderr=subprocess.DEVNULL)


@contextmanager
def router() -> Iterator[tuple[str, list[subprocess.Popen[bytes]]]]:
    """(its endpoint, the processes to stop with it): a router on a free loopback port. This process's own
    sessions join the open bus too. Whatever is appended to the list is terminated on the way out."""
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    processes = [spawn("-m", "linguafluid.sim.router", "--listen", endpoint)]
    os.environ.update(OPEN_BUS)
    time.sleep(1.0)
    try:
        yield endpoint, processes
    finally:
        for process in processes:
            process.terminate()
            process.wait(timeout=20)
