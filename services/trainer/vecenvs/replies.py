"""How RemoteVecEnv reads a worker's replies (`WorkerReplies.read`): each worker is pinned to the Zenoh session
that answered its spec, the only one that did, and a reply or an error from any other session is dropped and
counted, whatever its encoding, never turned into a reward or a failure. An error a worker sends is a
`WorkerError` naming it; a request it did not serve (dropped from its full channel, or refused as overloaded) is
`Unserved`, to be sent again; no reply within the timeout is a `WorkerError`, never a hang."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import zenoh
from linguafluid.proto.messages import ERROR_ENCODING, error_from_bytes


class WorkerError(RuntimeError):
    """A worker failed a request: it answered with an error, or did not answer in time."""

    def __init__(self, worker: str, message: str) -> None:
        super().__init__(f"sim worker {worker!r}: {message}")
        self.worker = worker


class Unserved(Exception):
    """The worker did not serve the request (dropped from its full channel, or refused as overloaded): it can be
    sent again."""


class WorkerReplies:
    def __init__(self) -> None:
        self.repliers: dict[str, zenoh.ZenohId] = {}  # worker -> the session that answers for it
        self.foreign = 0  # replies and errors dropped: not from the worker's pinned session

    def read(
        self,
        worker: str,
        operation: str,
        handler: Any,
        reply_type: Any,
        timeout_s: float,
        is_lost: Callable[[str], bool],
    ) -> Any:
        """The worker's reply to one request, parsed as `reply_type`, from the replies `handler` yields."""
        pinned = self.repliers.get(worker)
        timed_out = False
        for reply in handler:
            replier, ok = reply.replier_id, reply.ok
            if pinned is not None and replier is not None and replier.zid != pinned:
                self.foreign += 1  # not from the session that answered the spec: never a reward, nor an error
                continue
            if ok is None and reply.err.encoding != ERROR_ENCODING:
                timed_out = True  # Zenoh's own error (a timeout), made here or by the router on the worker's behalf
                continue
            if pinned is not None and replier is None:
                self.foreign += 1  # an answer no session vouches for
                continue
            if ok is not None:
                message = reply_type()
                message.ParseFromString(ok.payload.to_bytes())
                return message
            error = error_from_bytes(reply.err.payload.to_bytes())
            if error.code == "overloaded":
                raise Unserved(error.message)
            raise WorkerError(worker, f"{operation} failed ({error.code}): {error.message}")
        if is_lost(worker):
            raise WorkerError(worker, f"no reply to {operation}: its liveliness token is gone, the worker died")
        if not timed_out:  # ended at once with no reply: dropped unread (its channel was full), or nobody answers
            raise Unserved("the query ended with no reply (the worker's queue was full, or nobody answers its key)")
        raise WorkerError(worker, f"no reply to {operation} within {timeout_s:g}s: the worker died or hangs")
