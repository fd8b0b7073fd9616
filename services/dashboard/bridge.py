"""Zenoh to the hub: workers' liveliness tokens and state, their frames (only while a browser watches), and the
trainers' progress. Callbacks run on Zenoh's threads; they parse and hand over to the hub's loop, nothing more.
A message that does not parse is ignored: an observer never fails on a stranger's message. A worker's task and
name come from the key expression a message arrived on, never from its body, and a frame is only ever a PNG: a
publisher cannot speak for another key's worker, nor make the page serve script as a picture."""

from __future__ import annotations

import logging
import threading
from typing import Any

import numpy as np
import zenoh
from linguafluid.dashboard.hub import Hub
from linguafluid.proto import keys
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.proto.tensors import from_tensor

log = logging.getLogger("linguafluid.dashboard")


def _parse(message_type: Any, sample: zenoh.Sample) -> Any | None:
    message = message_type()
    try:
        message.ParseFromString(sample.payload.to_bytes())
    except Exception:
        return None
    return message


PNG_TYPE = "image/png"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _worker_of(sample: zenoh.Sample) -> tuple[str, str] | None:
    """(task, worker) of the key a state or frame was published on."""
    try:
        return keys.parse_worker_key(str(sample.key_expr))
    except ValueError:
        return None


class ZenohBridge:
    def __init__(self, session: zenoh.Session, hub: Hub) -> None:
        self.session = session
        self.hub = hub
        self._lock = threading.Lock()
        self._frames: zenoh.Subscriber | None = None
        self._subscribers = [
            session.liveliness().declare_subscriber(keys.workers_pattern(), self._on_token, history=True),
            session.declare_subscriber(keys.states_pattern(), self._on_state),
            session.declare_subscriber(keys.progress_pattern(), self._on_progress),
        ]

    def watch_frames(self, watching: bool) -> None:
        """Subscribe to the frames while someone watches: the workers render only while a subscriber matches."""
        with self._lock:
            if watching and self._frames is None:
                self._frames = self.session.declare_subscriber(keys.frames_pattern(), self._on_frame)
            elif not watching and self._frames is not None:
                self._frames.undeclare()
                self._frames = None

    def close(self) -> None:
        self.watch_frames(False)
        for subscriber in self._subscribers:
            subscriber.undeclare()

    def _on_token(self, sample: zenoh.Sample) -> None:
        try:
            task, worker = keys.parse_worker_key(str(sample.key_expr))
        except ValueError:
            return
        if sample.kind == zenoh.SampleKind.DELETE:
            self.hub.post(self.hub.worker_gone, worker)
        else:
            self.hub.post(self.hub.worker_alive, task, worker)

    def _on_state(self, sample: zenoh.Sample) -> None:
        message = _parse(pb.StateUpdate, sample)
        names = _worker_of(sample)
        if message is None or names is None:
            return
        try:
            metric = float(np.mean(from_tensor(message.physical_metric)))
        except ValueError:
            metric = float("nan")
        self.hub.post(
            self.hub.state,
            *names,
            int(message.total_steps),
            int(message.episodes),
            metric,
            list(message.finished_returns),
        )

    def _on_frame(self, sample: zenoh.Sample) -> None:
        message = _parse(pb.Frame, sample)
        names = _worker_of(sample)
        if message is None or names is None or message.media_type not in ("", PNG_TYPE):
            return
        if not message.image:  # the worker's env draws no picture
            self.hub.post(self.hub.no_frame, *names)
            return
        if not message.image.startswith(PNG_SIGNATURE):
            return
        self.hub.post(self.hub.frame, *names, message.image)

    def _on_progress(self, sample: zenoh.Sample) -> None:
        message = _parse(pb.TrainerProgress, sample)
        if message is None or not message.run:
            return
        point = {
            "steps": int(message.steps),
            "physical_return": message.physical_return,
            "semantic_reward": message.semantic_reward,
            "explained_variance": message.explained_variance,
            "cache_hit_rate": message.cache_hit_rate,
            "steps_per_second": message.steps_per_second,
            "unix_time": message.unix_time,
        }
        samples = [
            {"sentence": s.sentence, "semantic_reward": s.semantic_reward, "physical_reward": s.physical_reward}
            for s in message.samples
        ]
        self.hub.post(
            self.hub.progress, message.run, message.task, message.reward, int(message.total_steps), point, samples
        )
