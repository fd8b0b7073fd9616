"""Micro-batching: texts from concurrent requests are coalesced into one forward pass, run off the event loop.

A batch starts when the first text arrives and closes when it holds `max_batch` texts or `max_wait_s` has passed;
while a forward pass runs, new texts pile up and form the next batch, so load itself grows the batches. Identical
texts waiting or in flight share one computation.

Waiting texts queue per client (its API key, else its address: `callers.py`) and, within a client, per request. A
batch takes one text from each waiting client in turn, and within a client from each of its requests in turn: a
request of 1,024 texts holds up a concurrent request of two by at most the batch in flight, and two clients with
many large requests each hold up a third by no more (per request alone, they would take all but one text of every
batch). A batch also stops at `max_batch_chars` padded characters (its texts times its longest), so the batch in
flight is bounded in time as well as in texts: long texts make small batches.

A forward pass that fails is split in halves and each half tried again, down to single texts: only the text that
fails fails, and every other request in its batch gets its vectors.

A client holds at most `max_queue_per_client` waiting texts (beyond, QueueFullError for it alone), so one client
cannot fill the queue that every client shares. A request that is cancelled (its client hung up: the app's
`CancelOnDisconnect`) takes its waiting texts out of the queue, but those another request waits for too: nothing
is encoded for a client that is gone.
"""

from __future__ import annotations

import asyncio
import logging
from collections import deque
from collections.abc import Callable
from concurrent.futures import Executor
from itertools import count
from typing import Generic, TypeVar

Result = TypeVar("Result")
log = logging.getLogger("linguafluid.embedder")


class QueueFullError(RuntimeError):
    """More texts are waiting than the service accepts (`max_queue`)."""


class MicroBatcher(Generic[Result]):
    def __init__(
        self,
        compute: Callable[[list[str]], list[Result]],
        *,
        executor: Executor,
        max_batch: int,
        max_wait_s: float,
        max_queue: int,
        max_batch_chars: int | None = None,
        max_queue_per_client: int | None = None,
        on_abandoned: Callable[[int], None] | None = None,
    ) -> None:
        self._compute = compute
        self._executor = executor
        self.max_batch = max_batch
        self.max_batch_chars = max_batch_chars
        self.max_wait_s = max_wait_s
        self.max_queue = max_queue
        self.max_queue_per_client = max_queue_per_client or max_queue
        # client -> (request -> its texts in arrival order): clients in turn, and each client's requests in turn
        self._waiting: dict[str, dict[int, deque[str]]] = {}
        self._requests = count()
        self._count = 0  # texts waiting, all clients
        self._count_by_client: dict[str, int] = {}  # texts waiting, per client
        self._futures: dict[str, asyncio.Future[Result]] = {}  # waiting or in flight
        self._waiters: dict[str, int] = {}  # requests waiting for each text of _futures
        self._queued_by: dict[str, tuple[str, int]] = {}  # each waiting text: the (client, request) it queues under
        self._on_abandoned = on_abandoned  # told how many waiting texts were dropped: every request for them ended
        self._arrived = asyncio.Event()
        self._task: asyncio.Task[None] | None = None
        self._stopping = False
        self.restarts = 0  # times the watchdog restarted a dead loop

    @property
    def depth(self) -> int:
        return self._count

    def _take(self, size: int) -> list[str]:
        """Up to `size` waiting texts (and at most `max_batch_chars` padded characters, one text at least): one
        from each client in turn, each client's from its requests in turn; a client or request served goes to the
        back. A text that would overflow the characters waits at the front for the next batch."""
        batch: list[str] = []
        longest = 0
        while len(batch) < size and self._waiting:
            client, requests = next(iter(self._waiting.items()))
            request, queue = next(iter(requests.items()))
            padded = max(longest, len(queue[0])) * (len(batch) + 1)
            if batch and self.max_batch_chars is not None and padded > self.max_batch_chars:
                break
            text = queue.popleft()
            batch.append(text)
            del self._queued_by[text]
            longest = max(longest, len(text))
            self._count_by_client[client] -= 1
            del requests[request]
            if queue:
                requests[request] = queue
            del self._waiting[client]
            if requests:
                self._waiting[client] = requests
            else:
                del self._count_by_client[client]
        self._count -= len(batch)
        return batch

    def start(self) -> None:
        self._stopping = False
        self._task = asyncio.get_running_loop().create_task(self._run(), name="micro-batcher")
        self._task.add_done_callback(self._watchdog)

    def _watchdog(self, task: asyncio.Task[None]) -> None:
        """The batching loop never ends by itself: if it died (a bug, not an encoder failure, which the loop turns
        into request errors), fail every waiting request with the reason instead of leaving it hanging forever,
        and start a new loop."""
        if self._stopping or task.cancelled():
            return
        error = task.exception()
        log.error(
            "the micro-batcher stopped (%r); failing %d waiting texts and restarting it", error, len(self._futures)
        )
        self._waiting.clear()
        self._count_by_client.clear()
        self._waiters.clear()
        self._queued_by.clear()
        self._count = 0
        for future in self._futures.values():
            if not future.done():
                future.set_exception(RuntimeError(f"the micro-batcher failed: {error!r}"))
        self._futures.clear()
        self.restarts += 1
        self.start()

    async def stop(self) -> None:
        self._stopping = True
        if self._task is not None:
            self._task.cancel()
            await asyncio.gather(self._task, return_exceptions=True)
        for future in self._futures.values():
            if not future.done():
                future.set_exception(RuntimeError("the embedder is shutting down"))

    async def submit(self, texts: list[str], client: str = "") -> list[Result]:
        """The results of `texts`, computed in batches shared with other requests; `client` takes turns with the
        other clients waiting."""
        loop = asyncio.get_running_loop()
        distinct = list(dict.fromkeys(texts))
        new = [text for text in distinct if text not in self._futures]
        if self._count + len(new) > self.max_queue:
            raise QueueFullError(f"{self._count} texts already waiting (limit {self.max_queue})")
        mine = self._count_by_client.get(client, 0)
        if new and mine + len(new) > self.max_queue_per_client:
            raise QueueFullError(
                f"this client already has {mine} texts waiting (limit {self.max_queue_per_client} a client)"
            )
        request = next(self._requests)
        for text in new:
            self._futures[text] = loop.create_future()
            self._queued_by[text] = (client, request)
        if new:
            self._waiting.setdefault(client, {})[request] = deque(new)
            self._count_by_client[client] = mine + len(new)
            self._count += len(new)
            self._arrived.set()
        for text in distinct:
            self._waiters[text] = self._waiters.get(text, 0) + 1
        futures = [self._futures[text] for text in texts]
        # asyncio.wait does not cancel the shared futures when this request is cancelled (client went away).
        try:
            await asyncio.wait(set(futures))
        finally:
            self._release(distinct)
        errors = [future.exception() for future in futures]  # marks every failure as retrieved
        if first_error := next((error for error in errors if error is not None), None):
            raise first_error
        return [future.result() for future in futures]

    def _release(self, texts: list[str]) -> None:
        """A request waits no more (answered, or cancelled): of its texts, those no other request waits for and
        that still wait for the encoder leave the queue, and their futures end."""
        unwanted: dict[tuple[str, int], set[str]] = {}  # by the (client, request) each is queued under
        for text in texts:
            waiters = self._waiters.pop(text, 0) - 1
            if waiters > 0:
                self._waiters[text] = waiters
            elif text in self._queued_by:
                unwanted.setdefault(self._queued_by.pop(text), set()).add(text)
        for (client, request), dropped in unwanted.items():
            requests = self._waiting[client]
            kept = deque(text for text in requests[request] if text not in dropped)
            if kept:
                requests[request] = kept
            else:
                del requests[request]
                if not requests:
                    del self._waiting[client]
            for text in dropped:
                self._futures.pop(text).cancel()
            self._count -= len(dropped)
            self._count_by_client[client] -= len(dropped)
            if not self._count_by_client[client]:
                del self._count_by_client[client]
            if self._on_abandoned is not None:
                self._on_abandoned(len(dropped))

    async def _run(self) -> None:
        loop = asyncio.get_running_loop()
        while True:
            if not self._waiting:
                self._arrived.clear()
                await self._arrived.wait()
            deadline = loop.time() + self.max_wait_s
            while self._count < self.max_batch and (remaining := deadline - loop.time()) > 0:
                self._arrived.clear()
                try:
                    await asyncio.wait_for(self._arrived.wait(), remaining)
                except TimeoutError:
                    break
            await self._settle(loop, self._take(self.max_batch))

    async def _settle(self, loop: asyncio.AbstractEventLoop, batch: list[str]) -> None:
        """Compute a batch and hand each text its result; where the encoder fails, halve the batch and try each half,
        so that a failure reaches only the texts that cause it (log2 of the batch's size extra passes per bad text)."""
        try:
            results = await loop.run_in_executor(self._executor, self._compute, batch)
        except Exception as error:
            if len(batch) == 1:
                self._futures.pop(batch[0]).set_exception(error)
                return
            log.warning("a batch of %d texts failed (%r); retrying it in halves", len(batch), error)
            middle = len(batch) // 2
            await self._settle(loop, batch[:middle])
            await self._settle(loop, batch[middle:])
        else:
            for text, result in zip(batch, results, strict=True):
                self._futures.pop(text).set_result(result)
