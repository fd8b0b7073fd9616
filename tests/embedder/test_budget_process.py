"""Bounded work per key, against a real embedder process (MiniLM) over real HTTP: a client past its budget of new
texts a second gets 429 on every route that encodes (`/embed`, `/reward`, `/v1/proposals`) while another client is
served; a client that hangs up has its waiting texts dropped, not encoded."""

from __future__ import annotations

import time
from collections.abc import Iterator

import httpx
import pytest
from linguafluid.local import local_embedder

KEYS = {who: f"key-of-client-{who}-0123456789" for who in "abc"}
RATE = 10  # new texts a second per client: a debt of 100 texts lasts 10 s, however slowly this machine encodes


@pytest.fixture(scope="module")
def budgeted(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    keys = tmp_path_factory.mktemp("keys") / "keys.txt"
    keys.write_text("".join(f"{key}\n" for key in KEYS.values()))
    with local_embedder("all-MiniLM-L6-v2", timeout=120, client_texts_per_s=str(RATE), api_keys_file=str(keys)) as url:
        yield url


def _client(url: str, who: str, timeout: float = 120) -> httpx.Client:
    return httpx.Client(base_url=url, headers={"Authorization": f"Bearer {KEYS[who]}"}, timeout=timeout)


def _metric(url: str, name: str, having: str = "") -> float:
    """The sum of a metric's samples (those whose labels contain `having`)."""
    lines = httpx.get(f"{url}/metrics", headers={"Authorization": f"Bearer {KEYS['b']}"}, timeout=5).text.splitlines()
    return sum(float(line.rsplit(" ", 1)[1]) for line in lines if line.startswith(name + "{") and having in line)


def test_a_client_past_its_budget_waits_on_every_route_and_another_is_served(budgeted: str) -> None:
    stamp = time.time_ns()
    with _client(budgeted, "a") as a, _client(budgeted, "b") as b:
        burst = [f"{stamp} text {i} of a burst" for i in range(1024)]
        _into_debt(a, stamp, burst)
        # 40 to 100 texts in debt at 10 a second: every route that encodes refuses A for 4 to 10 s
        refusals = [
            a.post("/embed", json={"texts": [f"{stamp} new"]}),
            a.post("/reward", json={"goal": f"{stamp} goal", "descriptions": [f"{stamp} x"]}),
            a.post(
                "/v1/proposals",
                json={
                    "goal": f"{stamp} the pole stands upright",
                    "quantities": [{"name": "angle", "expression": "obs[0]", "target": 0.0}],
                    "observations": [[0.1 * i] for i in range(20)],
                    "physical_rewards": [-abs(0.1 * i) for i in range(20)],
                },
            ),
        ]
        for refused in refusals:
            assert refused.status_code == 429, refused.text
            assert refused.json()["error"]["type"] == "overloaded" and "new texts a second" in refused.text
            assert 1 <= int(refused.headers["Retry-After"]) <= 10
        assert a.post("/embed", json={"texts": burst[:8]}).status_code == 200  # cached texts cost nothing
        assert b.post("/reward", json={"goal": f"{stamp} goal", "descriptions": [f"{stamp} b"]}).status_code == 200
        time.sleep(int(refusals[0].headers["Retry-After"]) + 0.5)
        assert a.post("/embed", json={"texts": [f"{stamp} new"]}).status_code == 200


def _into_debt(client: httpx.Client, stamp: int, burst: list[str], at_least_s: int = 5) -> None:
    """Spends the client's balance (the burst), then sends 100 new texts at a time until the service refuses it for
    `at_least_s` seconds or more. The balance refills while each request is encoded, for as long as this machine
    takes, so a fixed count of texts leaves no fixed debt: the service's own Retry-After says when it is deep enough.
    A request is admitted at a balance of 0 or more, so the debt stays at most 100 texts (10 s)."""
    assert client.post("/embed", json={"texts": burst}).status_code == 200
    for attempt in range(20):
        probe = client.post("/embed", json={"texts": [f"{stamp} probe {attempt}"]})
        if probe.status_code == 429:
            retry_after = int(probe.headers["Retry-After"])
            if retry_after >= at_least_s:
                return
            time.sleep(retry_after)  # a shallow debt clears, so that the next 100 texts are admitted
        more = client.post("/embed", json={"texts": [f"{stamp} more {attempt}.{i}" for i in range(100)]})
        assert more.status_code in (200, 429), more.text
    raise AssertionError("the service never refused this client for long enough")


def test_the_waiting_texts_of_a_client_that_hangs_up_are_dropped(budgeted: str) -> None:
    stamp = time.time_ns()
    texts = [f"{stamp}-{i}: the pendulum swings through {i % 90} degrees, " + "fairly " * 100 for i in range(1024)]
    misses, abandoned = _metric(budgeted, "lf_embedder_cache_misses_total"), 0.0
    with _client(budgeted, "b", timeout=1.0) as b, pytest.raises(httpx.ReadTimeout):
        b.post("/embed", json={"texts": texts})  # hangs up after a second: a few batches of 1,024 are done
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and (queued_texts_of(budgeted) > 0 or abandoned == 0):
        abandoned = _metric(budgeted, "lf_embedder_texts_abandoned_total")
        time.sleep(0.2)
    time.sleep(1.0)  # the batch that was in flight ends
    encoded = _metric(budgeted, "lf_embedder_cache_misses_total") - misses
    assert abandoned > 500, f"{abandoned:.0f} dropped, {encoded:.0f} encoded"
    assert encoded + abandoned == len(texts)  # each text either encoded (before the hang-up) or dropped


def queued_texts_of(url: str) -> float:
    return _metric(url, "lf_embedder_queue_depth")


def test_the_python_client_waits_out_the_retry_after_and_gets_its_vectors(budgeted: str) -> None:
    """RewardClient, in debt: it waits what the 429's Retry-After says, once, rather than asking again at its own
    shorter back-off (0.1 s, doubling: six refusals in the 5 s this debt lasts), and succeeds."""
    from linguafluid.client import RewardClient

    stamp = time.time_ns()
    with _client(budgeted, "c") as c:
        _into_debt(c, stamp, [f"{stamp} debt {i}" for i in range(1024)])
    refused = _refusals(budgeted)
    with RewardClient(budgeted, api_key=KEYS["c"], retry_for_s=30) as client:
        start = time.monotonic()
        vectors = client.embed([f"{stamp} after the wait"])
        waited = time.monotonic() - start
    assert vectors.shape[0] == 1 and 1.0 <= waited < 20.0, waited
    assert _refusals(budgeted) - refused == 1


def _refusals(url: str) -> float:
    """429s the service has answered, by its own `lf_embedder_requests_total`."""
    return _metric(url, "lf_embedder_requests_total", having='status="429"')
