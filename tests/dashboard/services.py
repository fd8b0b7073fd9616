"""The dashboard's test topology as real processes on loopback: a Zenoh router, sim workers and the dashboard,
each connected to the router (as docker-compose.yml connects them), and a stepping client."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import httpx
import numpy as np
from linguafluid.local import free_port, stop_process
from linguafluid.trainer.vecenvs.remote import RemoteVecEnv

from tests.conftest import answers_200, wait_until


def spawn(*args: str, env: dict[str, str] | None = None) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env
    )


def stop(process: subprocess.Popen[bytes]) -> None:
    stop_process(process, grace_s=20)


@dataclass
class Topology:
    router: str  # the Zenoh endpoint everyone connects to
    url: str  # the dashboard's
    processes: dict[str, subprocess.Popen[bytes]]

    def start_worker(self, worker_id: str, task: str = "pendulum", envs: int = 1, *extra: str) -> None:
        self.processes[worker_id] = spawn(
            "linguafluid.sim", "--task", task, "--envs", str(envs), "--id", worker_id, "--connect", self.router, *extra
        )

    def stop_worker(self, worker_id: str) -> None:
        stop(self.processes.pop(worker_id))

    def state(self) -> dict:
        return httpx.get(f"{self.url}/api/state", timeout=5).json()

    def worker(self, worker_id: str) -> dict | None:
        return next((w for w in self.state()["workers"] if w["worker"] == worker_id), None)


@contextmanager
def topology(dashboard_env: dict[str, str] | None = None) -> Iterator[Topology]:
    """`dashboard_env`: variables for the dashboard's process on top of this one's (its key, for one)."""
    router = f"tcp/127.0.0.1:{free_port()}"
    port = free_port()
    processes = {"router": spawn("linguafluid.bus.router", "--listen", router)}
    env = {**os.environ, **dashboard_env} if dashboard_env else None
    processes["dashboard"] = spawn("linguafluid.dashboard", "--connect", router, "--port", str(port), env=env)
    stack = Topology(router, f"http://127.0.0.1:{port}", processes)
    try:
        wait_until(lambda: answers_200(f"{stack.url}/health"), 60, "the dashboard to answer /health")
        yield stack
    finally:
        for process in reversed(list(processes.values())):
            stop(process)


@contextmanager
def stepping(router: str, task: str = "pendulum") -> Iterator[RemoteVecEnv]:
    """A client stepping every worker of `task` with random actions, in a thread, until the block ends."""
    env = RemoteVecEnv(task, connect=[router], min_workers=1)
    done = threading.Event()

    def run() -> None:
        env.action_space.seed(0)
        env.reset()
        while not done.is_set():
            env.step(np.stack([env.action_space.sample() for _ in range(env.num_envs)]))
            time.sleep(0.005)

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    try:
        yield env
    finally:
        done.set()
        thread.join(timeout=10)
        env.close()
