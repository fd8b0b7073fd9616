"""Load on the service as users run it: 8 concurrent clients x 250 mixed requests (cached, uncached, OpenAI-shaped,
reward-spec, malformed) over real HTTP to `python -m linguafluid.embedder` with the real MiniLM model."""

from __future__ import annotations

import json
import math
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
import numpy as np
import pytest
from linguafluid.local import EmbedderProcess
from linguafluid.spec import RewardSpec

ROOT = Path(__file__).resolve().parents[2]
SPEC = RewardSpec.from_file(ROOT / "configs" / "pendulum.yaml").model_dump(exclude_none=True)

CLIENTS, REQUESTS = 8, 250
GOAL = "The pendulum is upright and still"
KNOWN = [f"The pendulum is tilted and swinging at {angle} degrees" for angle in range(16)]  # warmed: cache hits
RSS_GROWTH_LIMIT = 300 * 1024**2

# (method, path, body as bytes or JSON, what is wrong with it): each must be answered 4xx, never 5xx
MALFORMED: list[tuple[str, object, str]] = [
    ("/reward", b'{"goal": "x", "descriptions": [', "truncated JSON"),
    ("/reward", b"\xff\xfe not even text", "not UTF-8"),
    ("/reward", {"goal": GOAL, "descriptions": [1, 2]}, "numbers where texts belong"),
    ("/reward", {"goal": GOAL, "descriptions": []}, "no descriptions"),
    ("/reward", {"goal": GOAL, "descriptions": ["a"], "model": "no-such-model"}, "unknown model"),
    ("/reward", {"goal": GOAL, "descriptions": ["a"] * 1025}, "more texts than the limit"),
    ("/reward", {"goal": GOAL, "descriptions": ["x" * 2001]}, "a text over the length limit"),
    ("/reward", {"goal": "   ", "descriptions": ["a"]}, "a blank goal"),
    ("/reward", {"goal": GOAL, "descriptions": ["a"], "temperature": 1}, "an unknown field"),
    ("/embed", {"texts": "not a list"}, "a string where a list belongs"),
    ("/v1/embeddings", {"input": [[1, 2, 3]]}, "token ids"),
    ("/v1/embeddings", {"input": "a", "encoding_format": "int8"}, "an unknown encoding"),
    ("/v1/specs/{spec}/rewards", b'{"observations": [[1.0, NaN, 0.0]]}', "a NaN observation"),
    ("/v1/specs/{spec}/rewards", {"observations": [[1.0]]}, "an observation too short for the template"),
    ("/v1/specs/rs-000000000000000000000000/rewards", {"observations": [[1.0, 0.0, 0.0]]}, "an unknown spec"),
    ("/v1/specs", {**SPEC, "template": {**SPEC["template"], "quantities": {"deviation": "9**9**9"}}}, "9**9**9"),
]


def rss_bytes(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) * 1024
    raise AssertionError("no VmRSS in /proc status")


def request(http: httpx.Client, spec_id: str, client: int, index: int) -> tuple[str, int, str]:
    """One request of the mix; returns (kind, status, note)."""
    kind = ("cached", "uncached", "openai", "spec", "malformed")[index % 5]
    if kind == "spec":  # raw pendulum observations: the spec's sentences, nearly all cached after a few requests
        angles = np.random.default_rng(client * 1000 + index).uniform(-math.pi, math.pi, 8)
        body = {"observations": [[math.cos(a), math.sin(a), 0.5 * a] for a in angles]}
        response = http.post(f"/v1/specs/{spec_id}/rewards", json=body)
        if response.status_code == 200:
            payload = response.json()
            assert len(payload["rewards"]) == len(payload["sentences"]) == 8
            assert all(-2.0 <= r <= 2.0 for r in payload["rewards"])  # a contrast of two cosines
        return kind, response.status_code, "spec rewards"
    if kind == "cached":
        body: object = {"goal": GOAL, "descriptions": KNOWN[index % 16 :][:4]}
        path = "/reward"
    elif kind == "uncached":
        body = {"goal": GOAL, "descriptions": [f"client {client} request {index}: the pendulum is {index} degrees off"]}
        path = "/reward"
    elif kind == "openai":
        body = {"input": [KNOWN[index % 16], f"client {client} asks {index}"], "model": "all-MiniLM-L6-v2"}
        path = "/v1/embeddings"
    else:
        path, body, note = MALFORMED[(index // 5 + client) % len(MALFORMED)]
        path = path.replace("{spec}", spec_id)
        content = body if isinstance(body, bytes) else json.dumps(body).encode()
        response = http.post(path, content=content, headers={"content-type": "application/json"})
        return kind, response.status_code, note
    response = http.post(path, json=body)
    if response.status_code == 200 and kind != "openai":
        payload = response.json()
        assert len(payload["rewards"]) == len(payload["cached"]) == len(body["descriptions"])
        assert all(-1.0 <= r <= 1.0 for r in payload["rewards"])
    return kind, response.status_code, path


def one_client(url: str, spec_id: str, client: int) -> list[tuple[str, int, str]]:
    with httpx.Client(base_url=url, timeout=120) as http:
        return [request(http, spec_id, client, index) for index in range(REQUESTS)]


@pytest.mark.timeout(900)
def test_eight_clients_of_mixed_requests_get_no_server_error(tmp_path: Path) -> None:
    service = EmbedderProcess("all-MiniLM-L6-v2", cache_dir=str(tmp_path / "cache"), log=tmp_path / "embedder.log")
    url = service.start(180)
    try:
        httpx.post(f"{url}/reward", json={"goal": GOAL, "descriptions": KNOWN}, timeout=60).raise_for_status()
        spec_id = httpx.post(f"{url}/v1/specs", json=SPEC, timeout=60).json()["id"]
        before = rss_bytes(service.pid)
        with ThreadPoolExecutor(CLIENTS) as pool:
            # a dropped connection raises here (httpx.RemoteProtocolError / ReadError) and fails the test
            results = [r for rs in pool.map(lambda c: one_client(url, spec_id, c), range(CLIENTS)) for r in rs]
        growth = rss_bytes(service.pid) - before
        ready = httpx.get(f"{url}/ready", timeout=10).status_code
    finally:
        service.stop()
    assert len(results) == CLIENTS * REQUESTS
    statuses = Counter((kind, status) for kind, status, _ in results)
    assert not [r for r in results if r[1] >= 500], statuses
    good = [r for r in results if r[0] != "malformed"]
    assert all(status == 200 for _, status, _ in good), statuses
    bad = [r for r in results if r[0] == "malformed"]
    assert all(400 <= status < 500 for _, status, _ in bad), [r for r in bad if not 400 <= r[1] < 500]
    assert {note for _, _, note in bad} == {note for _, _, note in MALFORMED}  # every kind of bad input was sent
    assert sum(kind == "spec" for kind, _, _ in good) == CLIENTS * REQUESTS // 5
    assert growth < RSS_GROWTH_LIMIT, f"RSS grew by {growth / 1024**2:.0f} MB"
    assert ready == 200
