"""`WorkerLease`: a worker serves one trainer at a time.

The first reset that carries a lease (a trainer's random secret, and the public name of its liveliness token
lf/train/lease/<holder>) leases the worker to that trainer. From then on a reset or a step with another lease, or
none, is refused with the error `leased` and counted, never served: a second trainer cannot steer the envs a run
is training on. The lease ends when the holder's token goes (its trainer closed, or its session dropped); the
envs then need a reset. A request with no lease (a trainer of an older release) is served while no lease is held.

Liveliness changes wait in a channel that each request drains (no Python callback on a Zenoh thread). A reset
with another lease asks the bus once whether the holder's token is still up before refusing, so a trainer that
follows one that just closed is not refused for the moment the token's end takes to arrive. A lease is granted
only to a holder whose token is up; a token declared just before the reset may reach the worker just after it, so
the worker waits for it up to HOLDER_WAIT_S.
"""

from __future__ import annotations

import hmac
import logging
import time

import zenoh
from linguafluid.proto import keys
from linguafluid.proto.messages import BadRequestError

log = logging.getLogger("linguafluid.sim")

TOKEN_EVENTS = 1024  # liveliness changes of lease holders kept between two requests
HOLDER_TIMEOUT_S = 1.0  # how long a reset waits for the bus to say whether a lease holder's token is up
HOLDER_WAIT_S = 0.5  # how long a reset waits for a new holder's token to arrive
MAX_KNOWN_HOLDERS = 4096  # holders' tokens remembered as up (beyond: forgotten, and asked of the bus again)


class WorkerLease:
    def __init__(self, session: zenoh.Session) -> None:
        self.session = session
        self.refused = 0  # requests refused since the worker started: another trainer's, under a lease
        self.holder: str | None = None
        self._secret = b""
        self._up: set[str] = set()  # holders whose token is up, as far as the events have said
        self._events = session.liveliness().declare_subscriber(
            keys.leases_pattern(), zenoh.handlers.RingChannel(TOKEN_EVENTS), history=True
        )

    def admit(self, lease: bytes, holder: str, *, resetting: bool) -> bool:
        """Whether the request may be served (raises BadRequestError `leased` where it may not); True where the
        lease it was under has just ended, so that the envs need a reset before a step."""
        ended = self._drain()
        if self.holder is not None and hmac.compare_digest(lease, self._secret):
            return ended
        if self.holder is not None and resetting and lease and not self._holder_alive(self.holder):
            self._end("its token is gone")
            ended = True
        if self.holder is None:
            if lease and resetting:
                self._take(lease, holder)
            return ended
        self.refused += 1
        if self.refused in (1, 10, 100) or self.refused % 1000 == 0:
            log.warning("refused a request from another trainer (%d so far): leased by %s", self.refused, self.holder)
        raise BadRequestError(
            "leased",
            f"this worker is leased by another trainer ({self.holder}) until that trainer closes: "
            "start another worker for this trainer",
        )

    def close(self) -> None:
        self._events.undeclare()

    def _take(self, lease: bytes, holder: str) -> None:
        try:
            keys.check_name("lease holder", holder)
        except ValueError as error:
            raise BadRequestError("bad_request", str(error)) from None
        if not self._holder_alive(holder) and not self._token_arrives(holder):
            raise BadRequestError(
                "bad_request", f"a lease whose holder's token {keys.lease_key(holder)} is not up: declare it first"
            )
        self.holder, self._secret = holder, lease
        self._up.add(holder)  # (up, as just checked: another's reset then costs no question to the bus)
        log.info("leased to trainer %s", holder)

    def _end(self, why: str) -> None:
        log.info("the lease of trainer %s ended: %s", self.holder, why)
        self.holder, self._secret = None, b""

    def _drain(self) -> bool:
        """Applies the token events waiting; True where the held lease's token went."""
        ended = False
        while (sample := self._events.try_recv()) is not None:
            holder = str(sample.key_expr).rsplit("/", 1)[-1]
            if sample.kind == zenoh.SampleKind.PUT:
                if len(self._up) >= MAX_KNOWN_HOLDERS:
                    self._up.clear()
                self._up.add(holder)
                continue
            self._up.discard(holder)
            if holder == self.holder:
                self._end("its trainer closed, or its session dropped")
                ended = True
        return ended

    def _holder_alive(self, holder: str) -> bool:
        """Whether the holder's token is up: by the events drained so far, else by asking the bus."""
        if holder in self._up:
            return True
        replies = self.session.liveliness().get(keys.lease_key(holder), timeout=HOLDER_TIMEOUT_S)
        return any(reply.ok is not None for reply in replies)

    def _token_arrives(self, holder: str) -> bool:
        deadline = time.monotonic() + HOLDER_WAIT_S
        while time.monotonic() < deadline:
            time.sleep(0.01)
            self._drain()
            if holder in self._up:
                return True
        return False
