"""`python -m linguafluid.sim.watch [--task T] [--connect E]`: follow every worker's state stream live.

Prints one line per worker each interval: env-steps/s, episodes finished, mean return of recent episodes, and the
last physical metric (mean over the worker's envs).
"""

from __future__ import annotations

import argparse
import threading
import time
from collections import deque
from dataclasses import dataclass, field

import numpy as np
import zenoh
from linguafluid.bus.session import open_session
from linguafluid.proto import keys
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.proto.tensors import from_tensor
from linguafluid.reporting import StepRate


@dataclass
class WorkerSummary:
    task: str
    total_steps: int = 0
    episodes: int = 0
    metric: float = float("nan")
    returns: deque[float] = field(default_factory=lambda: deque(maxlen=20))
    rate: StepRate = field(default_factory=StepRate)

    def update(self, message: pb.StateUpdate) -> None:
        self.total_steps = message.total_steps
        self.episodes = message.episodes
        self.metric = float(np.mean(from_tensor(message.physical_metric)))
        self.returns.extend(message.finished_returns)
        self.rate.add(message.total_steps)

    def line(self, worker: str) -> str:
        mean_return = f"{np.mean(self.returns):10.2f}" if self.returns else "         -"
        return (
            f"{self.task:10s} {worker:24s} {self.rate.per_second():10.0f} {self.total_steps:12d} "
            f"{self.episodes:9d} {mean_return} {self.metric:12.4f}"
        )


class StateWatcher:
    """Keeps a summary per worker from the state stream (thread-safe: Zenoh calls `_on_sample` on its threads)."""

    def __init__(self, session: zenoh.Session, task: str | None = None) -> None:
        self.summaries: dict[str, WorkerSummary] = {}
        self._lock = threading.Lock()
        self._subscriber = session.declare_subscriber(keys.states_pattern(task), self._on_sample)

    def _on_sample(self, sample: zenoh.Sample) -> None:
        message = pb.StateUpdate()
        try:
            message.ParseFromString(sample.payload.to_bytes())
        except Exception:
            return  # not ours: an observer never fails on a stranger's message
        with self._lock:
            self.summaries.setdefault(message.worker, WorkerSummary(message.task)).update(message)

    def table(self) -> str:
        header = (
            f"{'task':10s} {'worker':24s} {'steps/s':>10s} {'env-steps':>12s} {'episodes':>9s} "
            f"{'return':>10s} {'metric':>12s}"
        )
        with self._lock:
            rows = [summary.line(worker) for worker, summary in sorted(self.summaries.items())]
        return "\n".join([header, *rows]) if rows else header + "\n(no state updates yet)"

    def close(self) -> None:
        self._subscriber.undeclare()


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m linguafluid.sim.watch", description=__doc__.split("\n")[0])
    parser.add_argument("--task", default=None, help="only this task (default: all)")
    parser.add_argument("--connect", action="append", default=[], metavar="ENDPOINT")
    parser.add_argument("--interval", type=float, default=1.0, help="seconds between summaries")
    parser.add_argument("--count", type=int, default=0, help="stop after this many summaries (0: never)")
    args = parser.parse_args(argv)
    with open_session(connect=args.connect) as session:
        watcher = StateWatcher(session, args.task)
        printed = 0
        try:
            while args.count == 0 or printed < args.count:
                time.sleep(args.interval)
                print(watcher.table(), flush=True)
                print(flush=True)
                printed += 1
        except KeyboardInterrupt:
            pass
        finally:
            watcher.close()


if __name__ == "__main__":
    main()
