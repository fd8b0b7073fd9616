"""A sim worker: hosts N envs of one task and serves them over Zenoh.

One queryable answers `lf/sim/<task>/<worker>/*` (spec, reset, step; anything else is an error reply); every step
is published on `.../state` while a subscriber matches (nobody watching: no state is built); a liveliness token
`lf/sim/<task>/<worker>` announces the worker. Queries wait in a bounded Zenoh channel that the worker's loop
receives from: no Python runs on Zenoh's threads, and a query crosses one thread hop, as a bare queryable's does.
The envs are stepped on that loop only.

A picture of the first env goes out on `.../frame` at most `frame_fps` times a second, and only while a subscriber
matches (Zenoh's matching status): with no dashboard watching, training pays nothing for it.

What a peer can make the worker hold is bounded: at most `MAX_PENDING` queries wait, and beyond that the oldest is
dropped, which finalizes it: its caller gets no reply at once, never a wait for its timeout (RemoteVecEnv reports the
worker overloaded). A payload longer than the largest request this worker's spec allows is refused (`too_large`)
before it is parsed. A worker serves one trainer at a time (`linguafluid.sim.lease`): another's resets and steps
are refused (`leased`), never served.
"""

from __future__ import annotations

import json
import logging
import threading
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
import zenoh
from linguafluid.proto import keys, step_reply
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.proto.messages import (
    ERROR_ENCODING,
    BadRequestError,
    add_infos,
    box_to_proto,
    error_bytes,
    set_action_space,
)
from linguafluid.proto.tensors import from_tensor, to_tensor
from linguafluid.sim import frames
from linguafluid.sim.actions import action_checker
from linguafluid.sim.batch import EnvBatch
from linguafluid.sim.lease import WorkerLease
from linguafluid.sim.tasks import SimTask

log = logging.getLogger("linguafluid.sim")

MAX_PENDING = 64  # queries waiting for the worker's loop; a trainer keeps one in flight per worker
IDLE_WAKE_S = 0.5  # at most this long between two looks at `stop` and the frame while no query comes
REQUEST_OVERHEAD = 4096  # bytes of a request beyond its action numbers (seq, shape, dtype, framing)


class SimWorker:
    def __init__(
        self,
        task: SimTask,
        num_envs: int,
        worker_id: str,
        session: zenoh.Session,
        make_kwargs: dict[str, Any] | None = None,
        frame_fps: float = 4.0,
        env_id: str | None = None,
    ) -> None:
        if num_envs < 1:
            raise ValueError("a worker hosts at least one env")
        if frame_fps < 0:
            raise ValueError("frame_fps must be >= 0 (0: never publish frames)")
        self.task = task
        self.worker_id = keys.check_name("worker", worker_id)
        self.session = session
        self.make_kwargs = dict(make_kwargs or {})
        self.env_id = task.check_env_id(env_id)
        # a derived task's envs are made to render (for the dashboard's frames), which their spec does not report
        drawing = task.frame_kwargs(self.env_id) if frame_fps > 0 else {}
        self.batch = EnvBatch(task.make_vec(num_envs, env_id=self.env_id, **self.make_kwargs, **drawing))
        # Reset once before serving: slow first resets (the LBM warm-up, JIT compiles) then happen before the
        # worker announces itself, not inside a client's request timeout.
        self.batch.reset()
        self._total_steps = 0
        self._episodes = 0
        self._returns = np.zeros(num_envs)
        self._needs_reset = True
        self._frame_interval = 1.0 / frame_fps if frame_fps > 0 else float("inf")
        self._next_frame = 0.0
        self._watched = threading.Event()  # set while a frame subscriber matches
        self._states_watched = threading.Event()  # set while a state subscriber matches
        self._frame_stale = True  # the envs changed since the last frame (or a new subscriber has none)
        self._said_no_frame = False  # the log line about an env that cannot draw, said once
        # the largest request a client of this worker can need: one float64 action vector per env
        self._checked_actions = action_checker(self.batch.action_space, num_envs)  # (refuses a space it cannot send)
        self.max_payload = REQUEST_OVERHEAD + 8 * num_envs * int(np.prod(self.batch.action_space.shape or ()))
        self._operations = self._operation_handlers()
        self._lease: WorkerLease | None = None  # declared by serve()
        self.spec = pb.EnvSpec(
            task=task.name,
            env_id=self.env_id,
            worker=self.worker_id,
            num_envs=num_envs,
            observation_space=box_to_proto(self.batch.observation_space),
            max_episode_steps=int(gym.spec(self.env_id).max_episode_steps or 0),
            physical_metric=task.physical_metric,
            make_kwargs_json=json.dumps(self.make_kwargs, sort_keys=True),
        )
        set_action_space(self.spec, self.batch.action_space)

    def serve(self, stop: threading.Event) -> None:
        """Serve until `stop` is set; declares and undeclares everything it owns."""
        queryable = self.session.declare_queryable(
            keys.operations_pattern(self.task.name, self.worker_id), zenoh.handlers.RingChannel(MAX_PENDING)
        )
        publisher = self.session.declare_publisher(keys.state_key(self.task.name, self.worker_id))
        frame_publisher = self.session.declare_publisher(keys.frame_key(self.task.name, self.worker_id))
        matching = frame_publisher.declare_matching_listener(self._on_matching)
        # (zenoh's annotations say matching_status is a bool; it is a MatchingStatus)
        if frame_publisher.matching_status.matching:  # type: ignore[attr-defined]
            self._watched.set()
        state_matching = publisher.declare_matching_listener(self._on_state_matching)
        if publisher.matching_status.matching:  # type: ignore[attr-defined]
            self._states_watched.set()
        self._lease = WorkerLease(self.session)
        token = self.session.liveliness().declare_token(keys.worker_key(self.task.name, self.worker_id))
        waker = threading.Thread(target=self._wake_while_idle, args=(stop,), name="lf-worker-waker", daemon=True)
        waker.start()
        zid = self.session.info.zid()  # what a trainer pins it by: workers: ["<name>@<this>"]
        log.info("worker %s serving %d x %s (Zenoh session %s)", self.worker_id, len(self.batch), self.env_id, zid)
        try:
            while not stop.is_set():
                query = queryable.recv()
                self._answer(query, publisher)
                self._publish_frame_if_due(frame_publisher)
        finally:
            stop.set()
            waker.join()
            token.undeclare()
            self._lease.close()
            matching.undeclare()
            state_matching.undeclare()
            frame_publisher.undeclare()
            publisher.undeclare()
            queryable.undeclare()
            self.batch.close()

    def _wake_while_idle(self, stop: threading.Event) -> None:
        """Zenoh's channel has no timed receive: while no query comes, this thread asks the worker's own spec
        (a query that stays in this session) when the loop must look up: `stop` was set, or a frame waits for a
        subscriber."""
        wake = self.session.declare_querier(
            keys.operation_key(self.task.name, self.worker_id, keys.SPEC),
            allowed_destination=zenoh.Locality.SESSION_LOCAL,
            timeout=IDLE_WAKE_S,
        )
        try:
            while not stop.wait(min(self._frame_interval, IDLE_WAKE_S)):
                if self._frame_stale and self._watched.is_set() and time.monotonic() >= self._next_frame:
                    wake.get()
            wake.get()
        finally:
            wake.undeclare()

    def _answer(self, query: zenoh.Query, publisher: zenoh.Publisher) -> None:
        with query:  # always finish the query, or the caller waits for its whole timeout
            operation = str(query.key_expr).rsplit("/", 1)[-1]
            body = query.payload
            try:
                size = len(body) if body is not None else 0
                if size > self.max_payload:  # refused before it is copied or parsed
                    message = f"a payload of {size} bytes; this worker's requests take at most {self.max_payload}"
                    raise BadRequestError("too_large", message)
                reply, after_reply = self._handle(operation, body.to_bytes() if body is not None else b"")
            except BadRequestError as error:
                if error.code != "leased":  # (the lease logs its own refusals, a few of a flood)
                    log.warning("rejected %s: %s", operation, error)
                query.reply_err(error_bytes(error.code, str(error)), encoding=ERROR_ENCODING)
                return
            except Exception as error:  # a bug or an env failure: report it, keep serving
                log.exception("failed to serve %s", operation)
                query.reply_err(error_bytes("internal", f"{type(error).__name__}: {error}"), encoding=ERROR_ENCODING)
                return
            query.reply(query.key_expr, reply)
            self._frame_stale = self._frame_stale or operation != keys.SPEC
        # the state update is built and published off the caller's round trip, and only for someone to read it
        if after_reply is not None and self._states_watched.is_set():
            publisher.put(after_reply())

    def _on_matching(self, status: zenoh.MatchingStatus) -> None:
        if status.matching:
            self._frame_stale = True
            self._watched.set()
        else:
            self._watched.clear()

    def _on_state_matching(self, status: zenoh.MatchingStatus) -> None:
        if status.matching:
            self._states_watched.set()
        else:
            self._states_watched.clear()

    def _publish_frame_if_due(self, publisher: zenoh.Publisher) -> None:
        now = time.monotonic()
        if not self._frame_stale or not self._watched.is_set() or now < self._next_frame:
            return
        self._next_frame, self._frame_stale = now + self._frame_interval, False
        try:
            image = self.task.frame(self.batch.first_env())
        except Exception as error:  # a picture must never stop the serving
            # an env that cannot draw (no render(), no OpenGL) is a fact, not a fault: one line, once; the frame
            # without an image tells the dashboard so, again a minute later for a dashboard that joins since
            if not self._said_no_frame:
                log.warning("no frame for this env (%s: %s)", type(error).__name__, error)
                log.debug("the frame's failure", exc_info=True)
                self._said_no_frame = True
            self._next_frame = now + 60.0
            publisher.put(self._frame_message().SerializeToString())
            return
        frame = self._frame_message()
        frame.media_type, frame.image = "image/png", frames.png(image)
        frame.height, frame.width = image.shape[:2]
        publisher.put(frame.SerializeToString())

    def _frame_message(self) -> pb.Frame:
        """A frame without its picture (alone, it says this worker has none to show)."""
        return pb.Frame(
            task=self.task.name, worker=self.worker_id, total_steps=self._total_steps, unix_time=time.time()
        )

    def _handle(self, operation: str, payload: bytes) -> tuple[bytes, Callable[[], bytes] | None]:
        handler = self._operations.get(operation)
        if handler is None:
            known = ", ".join(keys.OPERATIONS)
            raise BadRequestError("unknown_operation", f"unknown operation {operation!r}; known: {known}")
        return handler(payload)

    def _operation_handlers(self) -> dict[str, Callable[[bytes], tuple[bytes, Callable[[], bytes] | None]]]:
        """One handler per operation of `keys.OPERATIONS`: (reply, what to publish after the reply, if anything)."""
        handlers: dict[str, Callable[[bytes], tuple[bytes, Callable[[], bytes] | None]]] = {
            keys.SPEC: lambda _: (self.spec.SerializeToString(), None),
            keys.RESET: lambda payload: (self._reset(_parse(pb.ResetRequest, payload)), None),
            keys.STEP: lambda payload: self._step(_parse(pb.StepRequest, payload)),
        }
        assert tuple(handlers) == keys.OPERATIONS, "a worker answers exactly the operations keys.py names"
        return handlers

    def _admit(self, lease: bytes, holder: str, *, resetting: bool) -> None:
        """Refuses another trainer's request while a lease is held; the envs need a reset once a lease has ended."""
        if self._lease is not None and self._lease.admit(lease, holder, resetting=resetting):
            self._needs_reset = True

    def _reset(self, request: pb.ResetRequest) -> bytes:
        self._admit(request.lease, request.holder, resetting=True)
        seeds = list(request.seeds) or None
        if seeds is not None and len(seeds) != len(self.batch):
            raise BadRequestError("bad_request", f"{len(seeds)} seeds for {len(self.batch)} envs")
        observations, infos = self.batch.reset(seeds)
        self._returns[:] = 0.0
        self._needs_reset = False
        reply = pb.ResetReply(seq=request.seq, observations=to_tensor(observations))
        add_infos(reply.infos, infos)
        return reply.SerializeToString()

    def _step(self, request: pb.StepRequest) -> tuple[bytes, Callable[[], bytes]]:
        self._admit(request.lease, "", resetting=False)
        if self._needs_reset:
            raise BadRequestError("bad_request", "step before reset: call reset first")
        actions = self._check_actions(request.actions)
        result = self.batch.step(actions)
        self._total_steps += len(self.batch)
        self._returns += result.rewards
        finished: list[float] = []
        ended = result.terminated | result.truncated
        if ended.any():  # most steps end no episode
            finished = self._returns[ended].tolist()
            self._episodes += len(finished)
            self._returns[ended] = 0.0
        reply = step_reply.encode(request.seq, result, compact=request.compact_reply)
        total_steps, episodes = self._total_steps, self._episodes
        refused = self._lease.refused if self._lease is not None else 0

        def state_update() -> bytes:
            metric = [self.task.metric(r, info) for r, info in zip(result.rewards, result.infos, strict=True)]
            return pb.StateUpdate(
                task=self.task.name,
                worker=self.worker_id,
                seq=request.seq,
                total_steps=total_steps,
                episodes=episodes,
                rewards=to_tensor(result.rewards),
                physical_metric=to_tensor(np.asarray(metric)),
                finished_returns=finished,
                unix_time=time.time(),
                refused_leased=refused,
            ).SerializeToString()

        return reply, state_update

    def _check_actions(self, tensor: pb.Tensor) -> np.ndarray:
        try:
            return self._checked_actions(from_tensor(tensor))
        except ValueError as error:  # a malformed tensor (ValueError), or actions outside the space (BadActionError)
            raise BadRequestError("bad_action", str(error)) from error


def _parse(message_type: Any, payload: bytes) -> Any:
    message = message_type()
    try:
        message.ParseFromString(payload)
    except Exception as error:
        raise BadRequestError("bad_request", f"payload is not a {message_type.__name__}: {error}") from error
    return message
