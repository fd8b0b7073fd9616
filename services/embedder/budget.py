"""`TextBudget`: how many new texts one client may send the encoder a second.

A client (its API key, else its address: `callers.py`) has a balance of texts that refills at `per_second` up to
`burst`. A request is admitted while the balance is not negative and is charged the texts it sends the encoder
(those no cache holds), at each pass it makes (`/v1/proposals` makes one per candidate): one admitted request of any
size goes through whole, and a client that sends more than its rate on average waits: 429 with a Retry-After of the
seconds its debt takes to clear. `/reward`, `/embed`, `/v1/embeddings`, a spec's rewards, `/check` and
`/v1/proposals` all draw on the same balance. Work no request asked for (the warm-up: `callers.ANONYMOUS`) is not
charged.
"""

from __future__ import annotations

import contextvars
import math
import time
from collections import OrderedDict
from collections.abc import Callable

MAX_CLIENTS = 4096  # balances kept; the least recent client beyond them starts afresh (full)

# The request being served (`begin_request`, which the app's ClientIdentity calls for each): once it is admitted,
# its later passes are charged, not refused. Each request runs in a task of its own, with a copy of the context, so
# the holder is the request's alone; outside a request (no holder) every charge is checked.
_request: contextvars.ContextVar[list[bool] | None] = contextvars.ContextVar("linguafluid_budget_request", default=None)


def begin_request() -> None:
    """A new request starts in this context: not admitted yet."""
    _request.set([False])


class BudgetExceededError(RuntimeError):
    """The client has spent its texts for now: `retry_after` seconds until its balance is not negative."""

    def __init__(self, message: str, retry_after: float) -> None:
        super().__init__(message)
        self.retry_after = retry_after


class TextBudget:
    def __init__(self, per_second: float, burst: float, clock: Callable[[], float] = time.monotonic) -> None:
        self.per_second = per_second
        self.burst = burst
        self._clock = clock
        self._balances: OrderedDict[str, tuple[float, float]] = OrderedDict()  # client -> (balance, when)

    def charge(self, client: str, texts: int) -> None:
        """Charges `client` for `texts` new texts, or raises BudgetExceededError where its balance is negative."""
        if not client or texts <= 0:  # (callers.ANONYMOUS, "": work no request asked for)
            return
        now = self._clock()
        balance, then = self._balances.pop(client, (self.burst, now))
        balance = min(self.burst, balance + (now - then) * self.per_second)
        request = _request.get()
        if balance < 0 and not (request and request[0]):
            self._keep(client, balance, now)
            wait = -balance / self.per_second
            raise BudgetExceededError(
                f"this client has sent the encoder more than its {self.per_second:g} new texts a second "
                f"(LF_EMBEDDER_CLIENT_TEXTS_PER_S): retry in {wait:.1f} s",
                retry_after=wait,
            )
        self._keep(client, balance - texts, now)
        if request is not None:
            request[0] = True

    def _keep(self, client: str, balance: float, now: float) -> None:
        self._balances[client] = (balance, now)
        while len(self._balances) > MAX_CLIENTS:
            self._balances.popitem(last=False)


def retry_after_header(seconds: float) -> str:
    """Retry-After in whole seconds, at least one."""
    return str(max(1, math.ceil(seconds)))
