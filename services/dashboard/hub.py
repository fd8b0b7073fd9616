"""What the dashboard knows, and its fan-out to browsers.

Zenoh threads hand messages to the hub through its event loop (`Hub.post`); everything else runs on that loop.
Each browser is a `Client` with a bounded queue: one that falls `CLIENT_QUEUE` events behind is dropped (its
stream ends; the page's EventSource reconnects and starts from a fresh snapshot), never buffered without bound.
Worker figures change every env-step, so they go out in batches every `flush_s` seconds, not per step.

Everything the hub holds is bounded (`HubLimits`), since anyone on the bus can publish: so many workers and runs,
so many samples per run, so long a sentence, so large a frame. A worker known only from its states or frames, with
no liveliness token, expires `worker_expiry_s` after its last message; the least recently updated run gives way to
a new one. The snapshot is serialised at most once per `flush_s` (sooner when a worker or a run comes or goes),
however many browsers ask for it: a browser gets the figures of the last flush, then every change after it.
"""

from __future__ import annotations

import asyncio
import json
import math
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from linguafluid.reporting import StepRate, finite_or_null

CLIENT_QUEUE = 64  # events a browser may fall behind before it is dropped
CURVE_POINTS = 2000  # points kept per run (a run publishes one per rollout)
RATE_WINDOW = 20  # state updates over which steps/s is measured
PUBLIC_WORKER_FIELDS = ("worker", "task", "steps", "episodes", "steps_per_second", "metric", "last_return", "frame")


@dataclass(frozen=True)
class HubLimits:
    workers: int = 256
    runs: int = 32
    samples: int = 32  # sentence samples kept per run (a trainer sends 8)
    sentence_chars: int = 300
    name_chars: int = 128  # a run's, task's or reward's name in a trainer's progress (a run name is ~50)
    frame_bytes: int = 2 * 1024 * 1024  # a PNG; the largest task's is a few hundred KB
    frames_bytes: int = 64 * 1024 * 1024  # every worker's latest frame together; beyond, the oldest frames go
    browsers: int = 32  # open event streams; beyond, 503
    stream_s: float = 600.0  # an event stream ends after this long; a browser's EventSource reconnects in 2 s
    worker_expiry_s: float = 30.0  # a worker with no liveliness token, silent this long, is forgotten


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
    frame: int = 0  # version of the latest frame (0: none yet, -1: its env draws none)
    rate: StepRate = field(default_factory=lambda: StepRate(RATE_WINDOW), repr=False)
    token: bool = False  # its liveliness token is up (else it expires when silent)
    last_seen: float = field(default_factory=time.monotonic, repr=False)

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
    updated: float = field(default_factory=time.monotonic, repr=False)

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
    def __init__(self, flush_s: float = 0.25, limits: HubLimits | None = None) -> None:
        self.limits = limits or HubLimits()
        self.refused = 0  # messages dropped by the limits: a new worker beyond the cap, an oversized frame
        self._snapshot: str | None = None  # the serialised snapshot, and when it was made
        self._snapshot_at = 0.0
        self.workers: dict[str, WorkerView] = {}
        self.runs: dict[str, RunView] = {}
        self.frames: dict[str, Frame] = {}  # the oldest first
        self._frames_held = 0  # bytes of the frames kept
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
    def connect(self) -> Client | None:
        """A new browser's stream, or None when `limits.browsers` are open already."""
        if len(self.clients) >= self.limits.browsers:
            return None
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

    def snapshot_json(self) -> str:
        """`snapshot()` as JSON, made at most once per `flush_s`: browsers reconnecting in a loop cost a copy each,
        not a serialisation of every worker and run each."""
        now = time.monotonic()
        if self._snapshot is None or now - self._snapshot_at >= self.flush_s:
            self._snapshot, self._snapshot_at = json.dumps(self.snapshot(), separators=(",", ":")), now
        return self._snapshot

    def _view(self, task: str, worker: str, *, token: bool = False) -> WorkerView | None:
        """The worker's view, made if new and there is room; None (and counted) when the cap is reached."""
        view = self.workers.get(worker)
        if view is None:
            if len(self.workers) >= self.limits.workers and not (token and self._evict_tokenless()):
                self.refused += 1
                return None
            view = self.workers[worker] = WorkerView(worker, task)
            self._snapshot = None
        view.token = view.token or token
        view.last_seen = time.monotonic()
        return view

    def _evict_tokenless(self) -> bool:
        """Make room for a worker with a liveliness token: the longest-silent worker seen only by its state updates
        goes (those cost nothing to fake); False where every worker has a token."""
        tokenless = [view for view in self.workers.values() if not view.token]
        if not tokenless:
            return False
        self.worker_gone(min(tokenless, key=lambda view: view.last_seen).worker)
        return True

    def expire(self, now: float | None = None) -> None:
        """Forget workers that never had a liveliness token and have been silent for `worker_expiry_s`."""
        now = time.monotonic() if now is None else now
        for worker in [
            w for w, v in self.workers.items() if not v.token and now - v.last_seen > self.limits.worker_expiry_s
        ]:
            self.worker_gone(worker)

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
        new = worker not in self.workers
        if self._view(task, worker, token=True) is not None and new:
            self._changed.add(worker)

    def worker_gone(self, worker: str) -> None:
        if self.workers.pop(worker, None) is not None:
            self._snapshot = None
            self._drop_frame(worker)
            self._changed.discard(worker)
            self._broadcast(Event("worker-gone", {"worker": worker}))

    def state(self, task: str, worker: str, steps: int, episodes: int, metric: float, returns: list[float]) -> None:
        view = self._view(task, worker)  # a state update can overtake the liveliness token
        if view is None:
            return
        view.steps, view.episodes, view.metric = steps, episodes, metric
        if returns:
            view.last_return = returns[-1]
        view.rate.add(steps)
        view.steps_per_second = view.rate.per_second()
        self._changed.add(worker)

    def frame(self, task: str, worker: str, image: bytes) -> None:
        if len(image) > self.limits.frame_bytes:
            self.refused += 1
            return
        view = self._view(task, worker)
        if view is None:
            return
        view.frame = max(view.frame, 0) + 1  # after a no_frame (-1) too
        self._drop_frame(worker)
        while self.frames and self._frames_held + len(image) > self.limits.frames_bytes:
            self._drop_frame(next(iter(self.frames)))  # the oldest: its worker's next frame brings it back
        self.frames[worker] = Frame(image, view.frame)
        self._frames_held += len(image)
        self._broadcast(Event("frame", {"worker": worker, "version": view.frame}))

    def _drop_frame(self, worker: str) -> None:
        dropped = self.frames.pop(worker, None)
        if dropped is not None:
            self._frames_held -= len(dropped.image)

    def no_frame(self, task: str, worker: str) -> None:
        """The worker's env draws no picture: the page says so in the frame's place (version -1)."""
        view = self._view(task, worker)
        if view is None or view.frame < 0:
            return
        view.frame = -1
        self._drop_frame(worker)
        self._broadcast(Event("frame", {"worker": worker, "version": -1}))

    def progress(
        self, run: str, task: str, reward: str, total_steps: int, point: dict[str, Any], samples: list[dict[str, Any]]
    ) -> None:
        cut = self.limits.name_chars
        run, task, reward = run[:cut], task[:cut], reward[:cut]
        view = self.runs.get(run)
        if view is None or (view.points and point["steps"] < view.points[-1]["steps"]):
            # a new run, or the same run restarted from an earlier checkpoint: the curve starts again
            if view is None and len(self.runs) >= self.limits.runs:  # the least recently updated run gives way
                del self.runs[min(self.runs, key=lambda name: self.runs[name].updated)]
            view = self.runs[run] = RunView(run, task, reward)
        view.total_steps = total_steps
        view.updated = time.monotonic()
        view.points.append(finite_or_null(point))
        chars = self.limits.sentence_chars
        view.samples = finite_or_null(
            [{**sample, "sentence": str(sample["sentence"])[:chars]} for sample in samples[: self.limits.samples]]
        )
        self._snapshot = None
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
            self.expire()
            self.flush()
