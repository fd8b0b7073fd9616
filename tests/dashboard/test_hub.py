"""The hub's bookkeeping and fan-out, on its own event loop (no Zenoh, no HTTP)."""

from __future__ import annotations

import asyncio
import math

from linguafluid.dashboard.hub import CLIENT_QUEUE, Hub


def point(steps: int, value: float = -100.0) -> dict:
    return {"steps": steps, "physical_return": value, "semantic_reward": math.nan}


def run_on_loop(scenario) -> None:  # type: ignore[no-untyped-def]
    async def main() -> None:
        hub = Hub(flush_s=3600)  # flushed by hand
        hub.start()
        try:
            await scenario(hub)
        finally:
            await hub.stop()

    asyncio.run(main())


def test_a_browser_that_falls_behind_is_dropped_and_its_queue_freed() -> None:
    async def scenario(hub: Hub) -> None:
        fast, slow = hub.connect(), hub.connect()
        for steps in range(CLIENT_QUEUE + 10):
            hub.progress("r", "pendulum", "physical", 10_000, point(steps), [])
            while not fast.queue.empty():
                fast.queue.get_nowait()
        assert slow.dropped and slow not in hub.clients
        assert slow.queue.qsize() == 1 and slow.queue.get_nowait() is None  # only the end marker is left
        assert not fast.dropped and fast in hub.clients
        assert hub.dropped_clients == 1

    run_on_loop(scenario)


def test_frames_are_watched_only_while_a_browser_is_connected() -> None:
    calls: list[bool] = []

    async def scenario(hub: Hub) -> None:
        hub.on_watchers(calls.append)
        first, second = hub.connect(), hub.connect()
        hub.disconnect(first)
        assert calls == [True]
        hub.disconnect(second)
        hub.disconnect(second)  # twice (a stream ending after a drop): no second call
        assert calls == [True, False]

    run_on_loop(scenario)


def test_workers_come_and_go_and_batch_their_updates() -> None:
    async def scenario(hub: Hub) -> None:
        browser = hub.connect()
        hub.state("pendulum", "w1", 10, 0, -3.0, [])  # a state update may overtake the liveliness token
        hub.worker_alive("pendulum", "w1")
        hub.state("pendulum", "w1", 20, 1, -2.0, [-900.0])
        assert browser.queue.empty()  # nothing per step: updates go out in batches
        hub.flush()
        event = browser.queue.get_nowait()
        assert event.kind == "workers" and [w["steps"] for w in event.data["workers"]] == [20]
        assert event.data["workers"][0]["last_return"] == -900.0
        hub.frame("pendulum", "w1", b"\x89PNG...")
        assert browser.queue.get_nowait().data == {"worker": "w1", "version": 1}
        hub.worker_gone("w1")
        assert browser.queue.get_nowait().kind == "worker-gone"
        assert "w1" not in hub.workers and "w1" not in hub.frames
        hub.flush()
        assert browser.queue.empty()  # a gone worker sends no late update

    run_on_loop(scenario)


def test_a_restarted_run_starts_its_curve_again_and_nan_goes_out_as_null() -> None:
    async def scenario(hub: Hub) -> None:
        for steps in (2048, 4096, 6144):
            hub.progress("run-a", "burgers", "semantic", 10_000, point(steps), [])
        hub.progress("run-a", "burgers", "semantic", 10_000, point(4096, -50.0), [])  # resumed from a checkpoint
        view = hub.snapshot()["runs"][0]
        assert [p["steps"] for p in view["points"]] == [4096]
        assert view["points"][0]["semantic_reward"] is None

    run_on_loop(scenario)
