"""Between clients of one embedder: a big request does not hold up a small one, and `cached` flags tell a client
nothing about what another asked for. The real MiniLM model, over real HTTP where timing matters."""

from __future__ import annotations

import asyncio
import threading
import time

import httpx
from linguafluid.embedder.app import create_app
from linguafluid.embedder.settings import EmbedderSettings

from tests.conftest import wait_until

GOAL = "The pendulum is upright and still"


def queued_texts(url: str) -> float:
    """Texts waiting for the encoder now, by the service's `lf_embedder_queue_depth` gauge (all models)."""
    lines = httpx.get(f"{url}/metrics", timeout=5).text.splitlines()
    return sum(float(line.rsplit(" ", 1)[1]) for line in lines if line.startswith("lf_embedder_queue_depth{"))


def test_two_texts_are_not_held_up_behind_a_thousand(embedder_url: str) -> None:
    """One client embeds 1,024 new texts; another asks two new rewards while that runs. The two come back long
    before the thousand (before: the second request queued behind all 16 batches of the first)."""
    stamp = time.time_ns()
    texts = [
        f"Sample {stamp}-{i}: the pendulum swings through {i % 90} degrees, " + "fairly " * 20 for i in range(1024)
    ]
    finished: dict[str, float] = {}

    def big() -> None:
        with httpx.Client(base_url=embedder_url, timeout=300) as http:
            http.post("/embed", json={"texts": texts}).raise_for_status()
        finished["big"] = time.monotonic()

    started = time.monotonic()
    thread = threading.Thread(target=big)
    thread.start()
    # in flight: the big request's texts wait for the encoder (the service's own gauge says so)
    wait_until(lambda: queued_texts(embedder_url) > 0, 60, "the big request's texts in the encoder's queue")
    sent = time.monotonic()
    with httpx.Client(base_url=embedder_url, timeout=300) as http:
        small = http.post("/reward", json={"goal": GOAL, "descriptions": [f"{stamp} a", f"{stamp} b"]})
    finished["small"] = time.monotonic()
    thread.join()
    assert small.status_code == 200
    big_s, small_s = finished["big"] - started, finished["small"] - sent
    # a batch or two of compute against sixteen (before this, 0.93 of the big one's time on this machine)
    assert small_s < 0.5 * big_s, f"the small request took {small_s:.2f} s, the big one {big_s:.2f} s"


def test_cached_flags_speak_only_of_the_clients_own_requests() -> None:
    """Client A asks for a text; B then asks for the same one: B is told "not cached" (and gets the same reward),
    A is told "cached"."""
    settings = EmbedderSettings(models="all-MiniLM-L6-v2", precision="fp32")

    async def scenario() -> tuple[list[bool], ...]:
        app = create_app(settings)
        async with app.router.lifespan_context(app):
            clients = [
                httpx.AsyncClient(transport=httpx.ASGITransport(app=app, client=(host, 1234)), base_url="http://e")
                for host in ("10.0.0.1", "10.0.0.2")
            ]
            while (await clients[0].get("/ready")).status_code != 200:
                await asyncio.sleep(0.2)
            body = {"goal": GOAL, "descriptions": ["The pendulum hangs down, told only to A"]}
            answers = [await clients[i].post("/reward", json=body) for i in (0, 1, 0)]
            rewards = {a.json()["rewards"][0] for a in answers}
            assert len(rewards) == 1
            return tuple(a.json()["cached"] for a in answers)

    first_a, then_b, again_a = asyncio.run(scenario())
    assert (first_a, then_b, again_a) == ([False], [False], [True])
