"""Coalescing logic of the micro-batcher, with a recording compute function in place of a model."""

from __future__ import annotations

import asyncio
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest
from linguafluid.embedder.batching import MicroBatcher, QueueFullError


class RecordingCompute:
    def __init__(self, delay: float = 0.0, fail: bool = False) -> None:
        self.batches: list[list[str]] = []
        self.delay = delay
        self.fail = fail
        self.thread_names: set[str] = set()

    def __call__(self, texts: list[str]) -> list[str]:
        self.thread_names.add(threading.current_thread().name)
        self.batches.append(list(texts))
        time.sleep(self.delay)
        if self.fail:
            raise RuntimeError("encoder exploded")
        return [text.upper() for text in texts]


def run_with_batcher(compute: RecordingCompute, scenario, **limits):
    async def main():
        with ThreadPoolExecutor(1, thread_name_prefix="encoder") as executor:
            options = {"max_batch": 64, "max_wait_s": 0.005, "max_queue": 1000, **limits}
            batcher = MicroBatcher(compute, executor=executor, **options)
            batcher.start()
            try:
                return await scenario(batcher)
            finally:
                await batcher.stop()

    return asyncio.run(main())


def test_concurrent_requests_share_one_forward_pass() -> None:
    compute = RecordingCompute()

    async def scenario(batcher):
        return await asyncio.gather(*(batcher.submit([f"text {i}"]) for i in range(8)))

    results = run_with_batcher(compute, scenario)
    assert results == [[f"TEXT {i}"] for i in range(8)]
    assert len(compute.batches) == 1 and len(compute.batches[0]) == 8
    assert compute.thread_names == {"encoder_0"}  # off the event loop


def test_batches_are_capped_and_duplicates_computed_once() -> None:
    compute = RecordingCompute()

    async def scenario(batcher):
        first = batcher.submit([f"t{i}" for i in range(10)])
        second = batcher.submit(["t3", "t3", "new"])
        return await asyncio.gather(first, second)

    first, second = run_with_batcher(compute, scenario, max_batch=4)
    assert second == ["T3", "T3", "NEW"] and first[9] == "T9"
    assert all(len(batch) <= 4 for batch in compute.batches)
    flat = [text for batch in compute.batches for text in batch]
    assert sorted(flat) == sorted({*(f"t{i}" for i in range(10)), "new"})


def test_load_grows_batches_while_a_pass_runs() -> None:
    compute = RecordingCompute(delay=0.05)

    async def scenario(batcher):
        first = asyncio.ensure_future(batcher.submit(["a"]))
        await asyncio.sleep(0.02)  # the first pass is running now
        rest = [batcher.submit([f"b{i}"]) for i in range(5)]
        return await asyncio.gather(first, *rest)

    run_with_batcher(compute, scenario, max_wait_s=0.0)
    assert [len(batch) for batch in compute.batches] == [1, 5]


def test_encoder_failure_reaches_every_waiting_request_and_batcher_survives() -> None:
    compute = RecordingCompute(fail=True)

    async def scenario(batcher):
        outcomes = await asyncio.gather(batcher.submit(["x"]), batcher.submit(["y"]), return_exceptions=True)
        compute.fail = False
        return outcomes, await batcher.submit(["z"])

    outcomes, after = run_with_batcher(compute, scenario)
    assert all(isinstance(o, RuntimeError) and "exploded" in str(o) for o in outcomes)
    assert after == ["Z"]


def test_a_text_that_fails_the_encoder_fails_alone_and_its_batch_mates_get_their_vectors() -> None:
    class FailsOn(RecordingCompute):
        def __call__(self, texts: list[str]) -> list[str]:
            self.batches.append(list(texts))
            if "poison" in texts:
                raise ValueError("cannot tokenize")
            return [text.upper() for text in texts]

    compute = FailsOn()

    async def scenario(batcher):
        others = [batcher.submit([f"text {i}"]) for i in range(20)]
        return await asyncio.gather(batcher.submit(["poison"]), *others, return_exceptions=True)

    bad, *good = run_with_batcher(compute, scenario)
    assert isinstance(bad, ValueError) and "cannot tokenize" in str(bad)
    assert good == [[f"TEXT {i}"] for i in range(20)]
    assert compute.batches[0] == ["poison", *(f"text {i}" for i in range(20))]  # one batch, then its halves
    assert ["poison"] in compute.batches and len(compute.batches) <= 2 * 5 + 1


def test_queue_limit() -> None:
    compute = RecordingCompute(delay=0.05)

    async def scenario(batcher):
        running = asyncio.ensure_future(batcher.submit(["busy"]))
        await asyncio.sleep(0.01)
        waiting = asyncio.ensure_future(batcher.submit(["w1", "w2"]))
        await asyncio.sleep(0)
        with pytest.raises(QueueFullError):
            await batcher.submit(["w3", "w4"])
        return await asyncio.gather(running, waiting)

    assert run_with_batcher(compute, scenario, max_queue=3, max_wait_s=0.0) == [["BUSY"], ["W1", "W2"]]


def test_a_dead_batching_loop_fails_its_requests_and_restarts() -> None:
    """A compute that answers the wrong number of results breaks the loop itself (not an encoder error): the
    watchdog fails the waiting request instead of letting it hang, and the next request is served."""
    calls = {"n": 0}

    def wrong_once(texts: list[str]) -> list[str]:
        calls["n"] += 1
        return [] if calls["n"] == 1 else [text.upper() for text in texts]

    async def scenario(batcher: MicroBatcher) -> tuple[str, list[str], int]:
        with pytest.raises(RuntimeError, match="micro-batcher failed") as failed:
            await asyncio.wait_for(batcher.submit(["a", "b"]), timeout=5)
        again = await asyncio.wait_for(batcher.submit(["c"]), timeout=5)
        return str(failed.value), again, batcher.restarts

    message, again, restarts = run_with_batcher(wrong_once, scenario)
    assert "ValueError" in message and again == ["C"] and restarts == 1


def test_a_small_request_waits_for_at_most_the_batch_in_flight() -> None:
    """Fairness: 640 texts from one request (10 batches) and then 2 from another. The small one rides in the batch
    after the one in flight, not behind the other's 10."""
    compute = RecordingCompute(delay=0.02)

    async def scenario(batcher):
        big = asyncio.ensure_future(batcher.submit([f"big {i}" for i in range(640)]))
        await asyncio.sleep(0.005)  # the first batch of the big request is in flight
        small = await batcher.submit(["small 0", "small 1"])
        return small, big.done(), await big

    small, big_done_first, big = run_with_batcher(compute, scenario)
    assert small == ["SMALL 0", "SMALL 1"] and len(big) == 640 and not big_done_first
    carrying = [i for i, batch in enumerate(compute.batches) if "small 0" in batch]
    assert carrying == [1], [len(b) for b in compute.batches]  # the second batch, mixed with the big request's
    assert "small 1" in compute.batches[1] and len(compute.batches[1]) == 64


def test_clients_take_turns_however_many_requests_each_sends() -> None:
    """Two heavy clients with 8 requests of 64 texts in flight each, and a third with one request of 8 texts: every
    batch is shared out by client (about a third each), not by request (where the third would get 1 text in 17).
    The third's texts all ride in the first batch after they arrive."""
    compute = RecordingCompute(delay=0.02)

    async def scenario(batcher):
        heavy = [
            asyncio.ensure_future(batcher.submit([f"{client} {r}-{i}" for i in range(64)], client))
            for client in ("heavy-a", "heavy-b")
            for r in range(8)
        ]
        await asyncio.sleep(0.005)  # the first batch is in flight
        light = await batcher.submit([f"light {i}" for i in range(8)], "light")
        await asyncio.gather(*heavy)
        return light

    assert run_with_batcher(compute, scenario, max_batch=24, max_queue=2000) == [f"LIGHT {i}" for i in range(8)]
    carrying = [i for i, batch in enumerate(compute.batches) if any(t.startswith("light") for t in batch)]
    assert carrying == [1], [len(b) for b in compute.batches]
    shares = [sum(t.startswith(client) for t in compute.batches[1]) for client in ("heavy-a", "heavy-b", "light")]
    assert shares == [8, 8, 8], shares


def test_long_texts_make_smaller_batches() -> None:
    """At most max_batch_chars padded characters a pass (texts x the longest): 2,000-character texts go 4 at a
    time under 8,192; short ones still fill max_batch; a text longer than the budget goes alone."""
    compute = RecordingCompute()

    async def scenario(batcher):
        await batcher.submit(["x" * 1990 + f"{i:04d}" + "y" * 6 for i in range(12)])
        await batcher.submit([f"short {i:03d}" for i in range(128)])
        await batcher.submit(["z" * 9000, "a short one"])

    run_with_batcher(compute, scenario, max_batch=64, max_batch_chars=8192)
    sizes = [len(batch) for batch in compute.batches]
    assert sizes == [4, 4, 4, 64, 64, 1, 1], sizes


def test_one_client_cannot_fill_the_queue_every_client_shares() -> None:
    compute = RecordingCompute(delay=0.05)

    async def scenario(batcher):
        running = asyncio.ensure_future(batcher.submit(["busy"], "a"))
        await asyncio.sleep(0.01)
        waiting = asyncio.ensure_future(batcher.submit(["a1", "a2"], "a"))
        await asyncio.sleep(0)
        with pytest.raises(QueueFullError, match="this client already has 2"):
            await batcher.submit(["a3"], "a")
        others = await batcher.submit(["b1", "b2"], "b")  # another client still has room
        return await asyncio.gather(running, waiting), others

    assert run_with_batcher(compute, scenario, max_queue=10, max_queue_per_client=2, max_wait_s=0.0) == (
        [["BUSY"], ["A1", "A2"]],
        ["B1", "B2"],
    )


def test_a_cancelled_request_takes_its_waiting_texts_out_but_those_another_request_wants() -> None:
    """A request is cancelled (its client hung up) while a pass runs: of its waiting texts, only the one another
    request asked for too is encoded; the others leave the queue, counted."""
    compute = RecordingCompute(delay=0.1)
    dropped: list[int] = []

    async def scenario(batcher):
        running = asyncio.ensure_future(batcher.submit(["busy"], "a"))
        await asyncio.sleep(0.02)  # the pass for "busy" runs
        gone = asyncio.ensure_future(batcher.submit(["g1", "g2", "shared"], "a"))
        await asyncio.sleep(0)
        staying = asyncio.ensure_future(batcher.submit(["shared", "b1"], "b"))
        await asyncio.sleep(0)
        assert batcher.depth == 4
        gone.cancel()
        await asyncio.gather(gone, return_exceptions=True)
        assert batcher.depth == 2  # "shared" and "b1"
        return await asyncio.gather(running, staying)

    options = {"max_wait_s": 0.0, "on_abandoned": dropped.append}
    assert run_with_batcher(compute, scenario, **options) == [["BUSY"], ["SHARED", "B1"]]
    encoded = {text for batch in compute.batches for text in batch}
    assert encoded == {"busy", "shared", "b1"} and dropped == [2]
