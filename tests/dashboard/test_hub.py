"""The hub's bookkeeping and fan-out, on its own event loop (no Zenoh, no HTTP)."""

from __future__ import annotations

import asyncio
import json
import math
import time

from linguafluid.dashboard.hub import CLIENT_QUEUE, Hub, HubLimits


def point(steps: int, value: float = -100.0) -> dict:
    return {"steps": steps, "physical_return": value, "semantic_reward": math.nan}


def run_on_loop(scenario, limits: HubLimits | None = None) -> None:
    async def main() -> None:
        hub = Hub(flush_s=3600, limits=limits)  # flushed by hand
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


def test_what_anyone_on_the_bus_can_publish_is_bounded() -> None:
    limits = HubLimits(workers=3, runs=2, samples=4, sentence_chars=20, frame_bytes=1000, frames_bytes=2000)

    async def scenario(hub: Hub) -> None:
        for i in range(10):  # 10 workers: 3 are kept, the rest refused
            hub.state("pendulum", f"w{i}", 1, 0, 0.0, [])
        assert sorted(hub.workers) == ["w0", "w1", "w2"] and hub.refused == 7
        hub.frame("pendulum", "w0", b"\x89PNG" + b"\x00" * 2000)  # larger than a frame may be
        assert "w0" not in hub.frames and hub.refused == 8
        for _ in range(3):  # frames of 900 bytes from each worker, again and again: at most 2,000 bytes are held
            for worker in ("w0", "w1", "w2"):
                hub.frame("pendulum", worker, b"\x89PNG" + b"\x00" * 896)
                assert worker in hub.frames and hub._frames_held == sum(len(f.image) for f in hub.frames.values())
                assert hub._frames_held <= 2000
        assert list(hub.frames) == ["w1", "w2"]  # the oldest gave way; its worker's next frame brings it back
        samples = [{"sentence": "x" * 1000, "semantic_reward": 0.1, "physical_reward": -1.0}] * 50
        for run in ("a", "b", "c"):  # the least recently updated run gives way
            hub.progress(run, "pendulum", "semantic", 10, point(1), samples)
        assert sorted(hub.runs) == ["b", "c"]
        kept = hub.runs["c"].samples
        assert len(kept) == 4 and all(len(s["sentence"]) == 20 for s in kept)
        for i in range(2):  # names of megabytes are cut: 2 runs of 6 MiB names would hold 12 MiB
            hub.progress(f"{i}" + "r" * 6_000_000, "t" * 6_000_000, "s" * 6_000_000, 10, point(1), [])
        snapshot = hub.snapshot_json()
        assert len(snapshot) < 10_000 and all(len(name) <= hub.limits.name_chars for name in hub.runs)

    run_on_loop(scenario, limits)


def test_a_worker_with_a_token_displaces_a_tokenless_one_when_the_page_is_full() -> None:
    """State updates cost nothing to fake: a page full of token-less workers still takes a real one."""
    limits = HubLimits(workers=3)

    async def scenario(hub: Hub) -> None:
        for i in range(3):
            hub.state("pendulum", f"fake{i}", 1, 0, 0.0, [])
        hub.worker_alive("pendulum", "real")
        assert "real" in hub.workers and len(hub.workers) == 3 and "fake0" not in hub.workers
        for i in range(3):
            hub.worker_alive("pendulum", f"t{i}")  # tokens displace the token-less, never each other
        assert sorted(hub.workers) == ["real", "t0", "t1"] and hub.refused == 1

    run_on_loop(scenario, limits)


def test_a_worker_without_a_liveliness_token_expires_when_silent() -> None:
    async def scenario(hub: Hub) -> None:
        hub.worker_alive("pendulum", "real")
        hub.state("pendulum", "real", 1, 0, 0.0, [])
        hub.state("pendulum", "ghost", 1, 0, 0.0, [])  # states, but never a token
        hub.expire(now=time.monotonic() + hub.limits.worker_expiry_s / 2)
        assert sorted(hub.workers) == ["ghost", "real"]
        hub.expire(now=time.monotonic() + hub.limits.worker_expiry_s + 1)
        assert sorted(hub.workers) == ["real"]

    run_on_loop(scenario)


def test_the_snapshot_is_serialised_once_per_flush_and_browsers_are_capped() -> None:
    async def scenario(hub: Hub) -> None:
        hub.state("pendulum", "w0", 1, 0, 0.0, [])
        first = hub.snapshot_json()
        hub.state("pendulum", "w0", 2, 0, 0.0, [])  # a figure changes: the next flush carries it
        assert hub.snapshot_json() is first
        hub.state("pendulum", "w1", 1, 0, 0.0, [])  # a new worker: a new snapshot at once
        assert json.loads(hub.snapshot_json()) == hub.snapshot() and hub.snapshot_json() is not first
        clients = [hub.connect() for _ in range(hub.limits.browsers)]
        assert all(clients) and hub.connect() is None

    run_on_loop(scenario)


def test_a_browser_beyond_the_cap_gets_503() -> None:
    from fastapi.testclient import TestClient
    from linguafluid.dashboard.app import create_app

    with TestClient(create_app(hub=Hub(limits=HubLimits(browsers=0)))) as client:
        response = client.get("/events")
    assert response.status_code == 503 and response.headers["retry-after"] == "10"


def test_an_event_stream_ends_after_its_time_and_frees_its_slot() -> None:
    """A stream nobody reads events from (it gets only keep-alives) ends after `stream_s`; the slot it held is free
    again for the next browser (a real one reconnects by itself, `retry:` tells it when)."""
    from fastapi.testclient import TestClient
    from linguafluid.dashboard.app import create_app

    hub = Hub(limits=HubLimits(browsers=1, stream_s=0.5))
    with TestClient(create_app(hub=hub)) as client:
        for _ in range(2):  # the second stream gets the one slot because the first ended
            start = time.monotonic()
            with client.stream("GET", "/events") as response:
                assert response.status_code == 200
                lines = list(response.iter_lines())
            assert time.monotonic() - start < 5.0 and any(line.startswith("retry:") for line in lines)
            assert not hub.clients


def test_a_worker_whose_env_draws_no_picture_is_shown_as_such_once() -> None:
    async def scenario(hub: Hub) -> None:
        browser = hub.connect()
        hub.worker_alive("CartPole-v1", "w1")
        hub.frame("CartPole-v1", "w1", b"\x89PNG...")
        assert browser.queue.get_nowait().data == {"worker": "w1", "version": 1}
        hub.no_frame("CartPole-v1", "w1")
        assert browser.queue.get_nowait().data == {"worker": "w1", "version": -1}
        assert "w1" not in hub.frames and hub.workers["w1"].frame == -1
        hub.no_frame("CartPole-v1", "w1")  # said again a minute later: no second event
        assert browser.queue.empty()
        hub.frame("CartPole-v1", "w1", b"\x89PNG...")  # and a picture after all shows again
        assert browser.queue.get_nowait().data == {"worker": "w1", "version": 1}

    run_on_loop(scenario)
