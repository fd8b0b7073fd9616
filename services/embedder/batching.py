"""Micro-batching: texts from concurrent requests are coalesced into one forward pass, run off the event loop.

A batch starts when the first text arrives and closes when it holds `max_batch` texts or `max_wait_s` has passed;
while a forward pass runs, new texts pile up and form the next batch, so load itself grows the batches. Identical
texts waiting or in flight share one computation.

Waiting texts queue per client (its API key, else its address: `clients.py`) and, within a client, per request. A
batch takes one text from each waiting client in turn, and within a client from each of its requests in turn: a
request of 1,024 texts holds up a concurrent request of two by at most the batch in flight, and two clients with
many large requests each hold up a third by no more (per request alone, they would take all but one text of every
batch). A batch also stops at `max_batch_chars` padded characters (its texts times its longest), so the batch in
flight is bounded in time as well as in texts: long texts make small batches.

A forward pass that fails is split in halves and each half tried again, down to single texts: only the text that
fails fails, and every other request in its batch gets its vectors.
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
    ) -> None:
        self._compute = compute
        self._executor = executor
        self.max_batch = max_batch
        self.max_batch_chars = max_batch_chars
        self.max_wait_s = max_wait_s
        self.max_queue = max_queue
        # client -> (request -> its texts in arrival order): clients in turn, and each client's requests in turn
        self._waiting: dict[str, dict[int, deque[str]]] = {}
        self._requests = count()
        self._count = 0  # texts waiting, all clients
        self._futures: dict[str, asyncio.Future[Result]] = {}  # waiting or in flight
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
            longest = max(longest, len(text))
            del requests[request]
            if queue:
                requests[request] = queue
            del self._waiting[client]
            if requests:
                self._waiting[client] = requests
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
        new = [text for text in dict.fromkeys(texts) if text not in self._futures]
        if self._count + len(new) > self.max_queue:
            raise QueueFullError(f"{self._count} texts already waiting (limit {self.max_queue})")
        for text in new:
            self._futures[text] = loop.create_future()
        if new:
            self._waiting.setdefault(client, {})[next(self._requests)] = deque(new)
            self._count += len(new)
            self._arrived.set()
        futures = [self._futures[text] for text in texts]
        # asyncio.wait does not cancel the shared futures when this request is cancelled (client went away).
        await asyncio.wait(set(futures))
        errors = [future.exception() for future in futures]  # marks every failure as retrieved
        if first_error := next((error for error in errors if error is not None), None):
            raise first_error
        return [future.result() for future in futures]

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
