"""Real sim worker processes on loopback for the tests."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager

from linguafluid.local import free_port
from linguafluid.trainer.vecenvs.remote import RemoteVecEnv


class WorkerProcess:
    def __init__(
        self, task: str, envs: int, worker_id: str, port: int | None = None, extra: list[str] | None = None
    ) -> None:
        self.port = port or free_port()
        self.endpoint = f"tcp/127.0.0.1:{self.port}"
        self.worker_id = worker_id
        command = [
            sys.executable,
            "-m",
            "linguafluid.sim",
            "--task",
            task,
            "--envs",
            str(envs),
            "--id",
            worker_id,
            "--listen",
            self.endpoint,
            *(extra or []),
        ]
        self.process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)

    def stop(self) -> int:
        if self.process.poll() is None:
            self.process.terminate()
        try:
            return self.process.wait(timeout=20)
        finally:
            if self.process.stderr:
                self.process.stderr.close()


@contextmanager
def workers(task: str, specs: list[tuple[str, int]], extra: list[str] | None = None) -> Iterator[list[WorkerProcess]]:
    started = [WorkerProcess(task, envs, worker_id, extra=extra) for worker_id, envs in specs]
    try:
        yield started
    finally:
        for worker in started:
            if worker.process.poll() is None:
                worker.process.kill()
            worker.stop()


def remote(procs: list[WorkerProcess], **options: object) -> RemoteVecEnv:
    """A pendulum RemoteVecEnv over `procs`, waiting for every one of them."""
    return RemoteVecEnv("pendulum", connect=[p.endpoint for p in procs], min_workers=len(procs), **options)
