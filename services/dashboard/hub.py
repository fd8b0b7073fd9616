"""What the dashboard knows, and its fan-out to browsers.

Zenoh threads hand messages to the hub through its event loop (`Hub.post`); everything else runs on that loop.
Each browser is a `Client` with a bounded queue: one that falls `CLIENT_QUEUE` events behind is dropped (its
stream ends; the page's EventSource reconnects and starts from a fresh snapshot), never buffered without bound.
Worker figures change every env-step, so they go out in batches every `flush_s` seconds, not per step.
"""

from __future__ import annotations

import asyncio
import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from linguafluid.sim.watch import StepRate
from linguafluid.trainer.records import finite_or_null  # JSON has no NaN: figures not there yet go out as null

CLIENT_QUEUE = 64  # events a browser may fall behind before it is dropped
CURVE_POINTS = 2000  # points kept per run (a run publishes one per rollout)
RATE_WINDOW = 20  # state updates over which steps/s is measured
PUBLIC_WORKER_FIELDS = ("worker", "task", "steps", "episodes", "steps_per_second", "metric", "last_return", "frame")


@dataclass
class Event:
    kind: str  # the SSE event name: snapshot, workers, worker-gone, frame, progress
    data: dict[str, Any]


@dataclass(eq=False)  # compared (and hashed) by identity: the hub keeps a set of them
class Client:
    queue: asyncio.Queue[Event | None] = field(default_factory=lambda: asyncio.Queue(CLIENT_QUEUE))
    dropped: bool = False


@dataclass
class WorkerView:
    worker: str
    task: str
    steps: int = 0
    episodes: int = 0
    steps_per_second: float = 0.0
    metric: float = math.nan
    last_return: float = math.nan
    frame: int = 0  # version of the latest frame (0: none yet)
    rate: StepRate = field(default_factory=lambda: StepRate(RATE_WINDOW), repr=False)

    def public(self) -> dict[str, Any]:
        return finite_or_null({key: getattr(self, key) for key in PUBLIC_WORKER_FIELDS})


@dataclass
class RunView:
    run: str
    task: str
    reward: str
    total_steps: int = 0
    points: deque[dict[str, Any]] = field(default_factory=lambda: deque(maxlen=CURVE_POINTS))
    samples: list[dict[str, Any]] = field(default_factory=list)

    def public(self) -> dict[str, Any]:
        return {
            "run": self.run,
            "task": self.task,
            "reward": self.reward,
            "total_steps": self.total_steps,
            "points": list(self.points),
            "samples": self.samples,
        }


@dataclass
class Frame:
    image: bytes  # a PNG (the bridge takes nothing else)
    version: int


class Hub:
    def __init__(self, flush_s: float = 0.25) -> None:
        self.workers: dict[str, WorkerView] = {}
        self.runs: dict[str, RunView] = {}
        self.frames: dict[str, Frame] = {}
        self.clients: set[Client] = set()
        self.flush_s = flush_s
        self.dropped_clients = 0
        self._on_watchers: Callable[[bool], None] | None = None
        self._changed: set[str] = set()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._flusher: asyncio.Task[None] | None = None

    def on_watchers(self, callback: Callable[[bool], None]) -> None:
        """`callback(True)` when the first browser connects, `callback(False)` when the last leaves: frames are
        subscribed to only while someone watches."""
        self._on_watchers = callback

    # -- lifecycle (on the event loop) --
    def start(self) -> None:
        self._loop = asyncio.get_running_loop()
        self._flusher = self._loop.create_task(self._flush_forever())

    async def stop(self) -> None:
        if self._flusher is not None:
            self._flusher.cancel()
        for client in list(self.clients):
            self._drop(client)

    def post(self, method: Callable[..., None], *args: Any) -> None:
        """Run `method(*args)` on the hub's loop; safe from any thread (Zenoh's callbacks)."""
        if self._loop is not None and not self._loop.is_closed():
            self._loop.call_soon_threadsafe(method, *args)

    # -- browsers --
    def connect(self) -> Client:
        client = Client()
        self.clients.add(client)
        if len(self.clients) == 1 and self._on_watchers is not None:
            self._on_watchers(True)
        return client

    def disconnect(self, client: Client) -> None:
        if client in self.clients:
            self.clients.discard(client)
            if not self.clients and self._on_watchers is not None:
                self._on_watchers(False)

    def snapshot(self) -> dict[str, Any]:
        return {
            "workers": [view.public() for view in self.workers.values()],
            "runs": [view.public() for view in self.runs.values()],
        }

    def _broadcast(self, event: Event) -> None:
        for client in list(self.clients):
            try:
                client.queue.put_nowait(event)
            except asyncio.QueueFull:
                self._drop(client)

    def _drop(self, client: Client) -> None:
        """End a client's stream: empty its queue (freeing what it held) and wake it with the end marker."""
        client.dropped = True
        while not client.queue.empty():
            client.queue.get_nowait()
        client.queue.put_nowait(None)
        self.dropped_clients += 1
        self.disconnect(client)

    # -- what Zenoh reports (on the event loop, through `post`) --
    def worker_alive(self, task: str, worker: str) -> None:
        if worker not in self.workers:
            self.workers[worker] = WorkerView(worker, task)
            self._changed.add(worker)

    def worker_gone(self, worker: str) -> None:
        if self.workers.pop(worker, None) is not None:
            self.frames.pop(worker, None)
            self._changed.discard(worker)
            self._broadcast(Event("worker-gone", {"worker": worker}))

    def state(self, task: str, worker: str, steps: int, episodes: int, metric: float, returns: list[float]) -> None:
        view = self.workers.get(worker)
        if view is None:  # a state update can overtake the liveliness token
            view = self.workers[worker] = WorkerView(worker, task)
        view.steps, view.episodes, view.metric = steps, episodes, metric
        if returns:
            view.last_return = returns[-1]
        view.rate.add(steps)
        view.steps_per_second = view.rate.per_second()
        self._changed.add(worker)

    def frame(self, task: str, worker: str, image: bytes) -> None:
        view = self.workers.get(worker)
        if view is None:
            view = self.workers[worker] = WorkerView(worker, task)
        view.frame += 1
        self.frames[worker] = Frame(image, view.frame)
        self._broadcast(Event("frame", {"worker": worker, "version": view.frame}))

    def progress(
        self, run: str, task: str, reward: str, total_steps: int, point: dict[str, Any], samples: list[dict[str, Any]]
    ) -> None:
        view = self.runs.get(run)
        if view is None or (view.points and point["steps"] < view.points[-1]["steps"]):
            # a new run, or the same run restarted from an earlier checkpoint: the curve starts again
            view = self.runs[run] = RunView(run, task, reward)
        view.total_steps = total_steps
        view.points.append(finite_or_null(point))
        view.samples = finite_or_null(samples)
        self._broadcast(
            Event(
                "progress",
                {
                    "run": run,
                    "task": task,
                    "reward": reward,
                    "total_steps": total_steps,
                    "point": view.points[-1],
                    "samples": view.samples,
                    "restarted": len(view.points) == 1,
                },
            )
        )

    # -- batching --
    def flush(self) -> None:
        if self._changed:
            changed = [self.workers[w].public() for w in sorted(self._changed) if w in self.workers]
            self._changed.clear()
            if changed:
                self._broadcast(Event("workers", {"workers": changed}))

    async def _flush_forever(self) -> None:
        while True:
            await asyncio.sleep(self.flush_s)
            self.flush()
