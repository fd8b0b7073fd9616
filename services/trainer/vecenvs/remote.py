"""`RemoteVecEnv`: the envs of every live sim worker of a task, as one Stable-Baselines3 VecEnv.

step_async sends one Zenoh query per worker at once; step_wait gathers the replies. A worker that dies or hangs
gives no reply at all (Zenoh reports no error for that): after `timeout` seconds this raises `WorkerError` naming
the worker, so a trainer never hangs on a dead worker.

Each worker is pinned to the Zenoh session that answered its spec, the only one that did: a reply or an error from
any other session (one posing as the worker, which the router's access control refuses in the first place) is
dropped and counted in `foreign_replies`, whatever its encoding, never turned into a reward or a failure.

A worker that is overloaded drops the oldest waiting query (the query ends with no reply at once) or, in an older
release, answers `overloaded`: either way the request was not served, and it is sent again with back-off for up to
`timeout` seconds (`overload_retries` counts them) before the step fails naming the worker.

A trainer leases the workers it uses (`linguafluid.sim.lease`): its resets and steps carry a random secret of its
own, and its liveliness token lf/train/lease/<holder> keeps the lease while it is up. Another trainer's requests
to those workers are refused (`leased`), so a run's trajectory is its own; `close()` ends the lease.

No Python callback runs on a Zenoh thread: liveliness changes wait in a channel that each request drains. A callback
would hold a non-daemon thread that keeps the interpreter from exiting when a script forgets `close()`; with the
channel, a script that exits (or raises) without closing ends at once. `RemoteVecEnv` is also a context manager.
"""

from __future__ import annotations

import itertools
import json
import secrets
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
import zenoh
from gymnasium import spaces
from linguafluid.bus.session import discover_workers, open_session
from linguafluid.proto import keys, step_reply
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.proto.messages import (
    action_space_of,
    box_from_proto,
    info_from_proto,
)
from linguafluid.proto.tensors import from_tensor, write_tensor
from linguafluid.sim.batch import sb3_infos
from linguafluid.trainer.vecenvs.base import OpaqueVecEnv
from linguafluid.trainer.vecenvs.replies import Unserved, WorkerError, WorkerReplies
from stable_baselines3.common.vec_env.base_vec_env import VecEnvObs, VecEnvStepReturn

LIVELINESS_EVENTS = 1024  # liveliness changes kept between two requests; the oldest go first beyond it


class RemoteVecEnv(OpaqueVecEnv):
    def __init__(
        self,
        task: str,
        *,
        connect: list[str] | None = None,
        workers: Sequence[str] | None = None,
        min_workers: int = 1,
        discovery_timeout: float = 30.0,
        timeout: float = 1.5,
        session: zenoh.Session | None = None,
        make_kwargs: dict[str, Any] | None = None,
        env_id: str | None = None,
    ) -> None:
        """Connect to `connect` endpoints (or LF_ZENOH_CONNECT), then use `workers` or wait up to
        `discovery_timeout` s for at least `min_workers` live workers of `task`. A worker named "name@<session id>"
        must be answered for by that Zenoh session (its id in hex, as `linguafluid watch` and the worker's log show
        it). With `env_id` and `make_kwargs`, every worker must host that env made with exactly those arguments (a
        config and its workers must agree)."""
        self.task = keys.check_name("task", task)
        self.timeout = timeout
        self._owns_session = session is None
        session = session or open_session(connect=connect or [], wait_s=discovery_timeout)
        self.session: zenoh.Session | None = session  # None once closed
        self._lost: set[str] = set()  # workers whose liveliness token went away
        self._replies = WorkerReplies()  # the session pinned for each worker, and the replies dropped
        self.overload_retries = 0
        self._liveliness = None
        self._lease, self._holder = secrets.token_bytes(16), secrets.token_hex(8)
        # declared before any reset, so that a worker finds it up when it grants the lease
        self._lease_token: Any = session.liveliness().declare_token(keys.lease_key(self._holder))
        pinned_sessions = dict(_pinned(entry) for entry in workers or [])
        try:
            self.workers = self._wait_for_workers(list(pinned_sessions), min_workers, discovery_timeout)
            self._liveliness = session.liveliness().declare_subscriber(
                keys.workers_pattern(self.task), zenoh.handlers.RingChannel(LIVELINESS_EVENTS)
            )
            self.specs = {w: self._fetch_spec(w, discovery_timeout) for w in self.workers}
            for worker, session_id in pinned_sessions.items():
                answering = str(self._replies.repliers.get(worker, ""))
                if session_id is not None and answering != session_id:
                    raise WorkerError(worker, f"answered by Zenoh session {answering}, not the pinned {session_id}")
        except Exception:
            self.close()
            raise
        first = self.specs[self.workers[0]]
        observation_space = box_from_proto(first.observation_space)
        action_space = action_space_of(first)
        for worker, spec in self.specs.items():
            if box_from_proto(spec.observation_space) != observation_space or action_space_of(spec) != action_space:
                raise WorkerError(worker, "its spaces differ from those of the other workers")
        # Pre-declared queriers: about 2x cheaper per request than session.get on the hot path. Every queryable on
        # the key is asked and every reply kept (no consolidation), so a foreign reply cannot hide the worker's own.
        self._queriers = {
            (worker, operation): session.declare_querier(
                keys.operation_key(self.task, worker, operation),
                timeout=timeout,
                express=True,
                target=zenoh.QueryTarget.ALL,
                consolidation=zenoh.ConsolidationMode.NONE,
            )
            for worker in self.workers
            for operation in (keys.RESET, keys.STEP)
        }
        if env_id is not None:
            self._check_env_id(env_id)
        if make_kwargs is not None:
            self._check_make_kwargs(make_kwargs)
        counts = [self.specs[w].num_envs for w in self.workers]
        self._slices = dict(zip(self.workers, _slices(counts), strict=True))
        self._seq = 0
        self._pending: dict[str, tuple[bytes, Any]] = {}  # worker -> (its step request, its replies)
        super().__init__(sum(counts), observation_space, action_space)

    # discovery -------------------------------------------------------------------------------------------------

    def _drain_liveliness(self) -> None:
        """A worker's token is undeclared when it stops or its session drops (kill -9 closes its connections at
        once): the next request to it fails at once, naming it, instead of waiting out a query timeout."""
        if self._liveliness is None:
            return
        while (sample := self._liveliness.try_recv()) is not None:
            if sample.kind == zenoh.SampleKind.DELETE:
                try:
                    self._lost.add(keys.parse_worker_key(str(sample.key_expr))[1])
                except ValueError:  # a token that named no worker (a wildcard): no worker of this env was lost
                    continue

    def lost_workers(self) -> list[str]:
        """This env's workers whose liveliness token is gone (they stopped or died), as far as the bus has said."""
        self._drain_liveliness()
        return sorted(set(self.workers) & self._lost) if self._lost else []  # an empty set costs nothing per step

    def _check_alive(self) -> None:
        if lost := self.lost_workers():
            raise WorkerError(lost[0], "its liveliness token is gone: the worker stopped or died")

    def _check_env_id(self, wanted: str) -> None:
        for worker, spec in self.specs.items():
            if spec.env_id != wanted:
                self.close()
                raise WorkerError(
                    worker, f"hosts {spec.env_id}, but this run needs {wanted}: start it with --env-id {wanted}"
                )

    def _check_make_kwargs(self, wanted: dict[str, Any]) -> None:
        for worker, spec in self.specs.items():
            served = json.loads(spec.make_kwargs_json or "{}")
            if served != wanted:
                flags = " ".join(f"--env {key}={value}" for key, value in sorted(wanted.items())) or "no --env flags"
                self.close()
                raise WorkerError(
                    worker,
                    f"hosts {spec.env_id} made with {served}, but this run needs {wanted}: start it with {flags}",
                )

    def _live_session(self) -> zenoh.Session:
        if self.session is None:
            raise RuntimeError("this RemoteVecEnv is closed")
        return self.session

    def _wait_for_workers(self, wanted: list[str], min_workers: int, timeout: float) -> list[str]:
        deadline = time.monotonic() + timeout
        while True:
            live = discover_workers(self._live_session(), self.task, timeout=min(1.0, timeout))
            if wanted and set(wanted) <= set(live):
                return wanted
            if not wanted and len(live) >= max(min_workers, 1):
                return live
            if time.monotonic() > deadline:
                missing = sorted(set(wanted) - set(live)) if wanted else []
                detail = f"missing {missing}" if missing else f"found {len(live)} of {max(min_workers, 1)}"
                raise TimeoutError(
                    f"no sim workers for task {self.task!r} after {timeout:.0f}s ({detail}; live: {live})"
                )
            time.sleep(0.1)

    def _fetch_spec(self, worker: str, timeout: float) -> pb.EnvSpec:
        """The worker's spec, from the one session that answers for it: two answering is an error naming both."""
        replies = list(
            self._live_session().get(
                keys.operation_key(self.task, worker, keys.SPEC),
                timeout=min(timeout, 5.0),
                target=zenoh.QueryTarget.ALL,
                consolidation=zenoh.ConsolidationMode.NONE,
            )
        )
        repliers = {reply.replier_id.zid for reply in replies if reply.ok is not None and reply.replier_id}
        if len(repliers) > 1:
            names = ", ".join(sorted(str(zid) for zid in repliers))
            raise WorkerError(worker, f"{len(repliers)} Zenoh sessions answer as this worker ({names}): none is used")
        try:
            spec = self._receive(worker, keys.SPEC, iter(replies), pb.EnvSpec)
        except Unserved as unserved:
            raise WorkerError(worker, f"no spec: {unserved}") from None
        if repliers:
            self._replies.repliers[worker] = repliers.pop()
        return spec

    # requests --------------------------------------------------------------------------------------------------

    def _send(self, worker: str, operation: str, payload: bytes) -> Any:
        return self._queriers[(worker, operation)].get(payload=payload)

    def _gather(self, worker: str, operation: str, payload: bytes, handler: Any, reply_type: Any) -> Any:
        """The worker's reply to a sent request; one it did not serve is sent again, with back-off, until `timeout`
        seconds have passed."""
        deadline, delay = None, 0.001
        while True:
            try:
                return self._receive(worker, operation, handler, reply_type)
            except Unserved as unserved:
                now = time.monotonic()
                deadline = deadline or now + self.timeout
                if now + delay > deadline:
                    raise WorkerError(worker, f"{operation} not served for {self.timeout:g}s: {unserved}") from None
                self.overload_retries += 1
                time.sleep(delay)
                delay = min(2 * delay, 0.1)
                handler = self._send(worker, operation, payload)

    def _receive(self, worker: str, operation: str, handler: Any, reply_type: Any) -> Any:
        return self._replies.read(worker, operation, handler, reply_type, self.timeout, self._is_lost)

    def _is_lost(self, worker: str) -> bool:
        self._drain_liveliness()
        return worker in self._lost

    @property
    def foreign_replies(self) -> int:
        """Replies and errors dropped because the worker's pinned session did not send them."""
        return self._replies.foreign

    def _check_seq(self, worker: str, reply: Any) -> None:
        if reply.seq != self._seq:
            raise WorkerError(worker, f"reply to request {reply.seq}, expected {self._seq}")

    # VecEnv ----------------------------------------------------------------------------------------------------

    def reset(self) -> VecEnvObs:
        seeds = self._seeds_for_reset()
        self._check_alive()
        self._seq += 1
        sent = {}
        for worker in self.workers:
            part = self._slices[worker]
            request = pb.ResetRequest(seq=self._seq, seeds=[] if seeds is None else seeds[part])
            request.lease, request.holder = self._lease, self._holder
            payload = request.SerializeToString()
            sent[worker] = (payload, self._send(worker, keys.RESET, payload))
        box = self.observation_space
        assert isinstance(box, spaces.Box)  # (box_from_proto's)
        observations = np.empty((self.num_envs, *box.shape), box.dtype)
        for worker, (payload, handler) in sent.items():
            reply = self._gather(worker, keys.RESET, payload, handler, pb.ResetReply)
            self._check_seq(worker, reply)
            part = self._slices[worker]
            observations[part] = from_tensor(reply.observations)
            self.reset_infos[part] = [info_from_proto(info) for info in reply.infos]
        self._reset_seeds()
        self._reset_options()
        return observations

    def step_async(self, actions: np.ndarray) -> None:
        actions = np.asarray(actions)
        if actions.shape[0] != self.num_envs:
            raise ValueError(f"{actions.shape[0]} actions for {self.num_envs} envs")
        self._check_alive()
        self._seq += 1
        for worker in self.workers:
            request = pb.StepRequest(seq=self._seq, compact_reply=True, lease=self._lease)
            write_tensor(request.actions, actions[self._slices[worker]])
            payload = request.SerializeToString()
            self._pending[worker] = (payload, self._send(worker, keys.STEP, payload))

    def step_wait(self) -> VecEnvStepReturn:
        pending, self._pending = self._pending, {}
        parts = []
        for worker, (payload, handler) in pending.items():
            reply = self._gather(worker, keys.STEP, payload, handler, pb.StepReply)
            self._check_seq(worker, reply)
            try:
                step = step_reply.decode(reply, self.specs[worker].num_envs)
            except ValueError as error:
                raise WorkerError(worker, f"a malformed step reply: {error}") from None
            dones, infos = sb3_infos(step.infos, step.terminated, step.truncated, step.terminal_observations)
            parts.append((step.observations, step.rewards, dones, infos))  # as SB3's DummyVecEnv gives them
        if len(parts) == 1:  # one worker: its arrays as they are
            observations, rewards, dones, infos = parts[0]
            return observations, rewards.astype(np.float32), dones, infos  # float32, as DummyVecEnv stores them
        observations, rewards, dones = (np.concatenate([part[i] for part in parts]) for i in range(3))
        return observations, rewards.astype(np.float32), dones, [info for part in parts for info in part[3]]

    def __enter__(self) -> RemoteVecEnv:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    def close(self) -> None:
        """Ends the leases (the workers serve another trainer next) and, where it owns it, the session."""
        if self._liveliness is not None:
            self._liveliness.undeclare()
            self._liveliness = None
        if self._lease_token is not None:
            self._lease_token.undeclare()
            self._lease_token = None
        if self._owns_session and self.session is not None:
            self.session.close()
            self.session = None


def _pinned(entry: str) -> tuple[str, str | None]:
    """ "name" or "name@<session id>" -> (name, the session id or None)."""
    name, _, session_id = entry.partition("@")
    return keys.check_name("worker", name), session_id.lower() or None


def _slices(counts: list[int]) -> list[slice]:
    bounds = np.cumsum([0, *counts]).tolist()
    return [slice(a, b) for a, b in itertools.pairwise(bounds)]
