"""Bad text is the sender's problem only, against a real embedder process (MiniLM): a lone surrogate is a 422
naming its index on every text route, and requests from another client sent at the same time all get their
vectors."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest

LONE = '"a \\ud800 b"'  # JSON's escape of a lone surrogate: valid JSON, not valid Unicode


@pytest.mark.parametrize(
    ("path", "body", "field"),
    [
        ("/reward", '{"goal": "g", "descriptions": ["fine", ' + LONE + "]}", "descriptions[1]"),
        ("/embed", '{"texts": [' + LONE + "]}", "texts[0]"),
        ("/v1/embeddings", '{"input": ["fine", "also fine", ' + LONE + "]}", "input[2]"),
        ("/reward", '{"goal": ' + LONE + ', "descriptions": ["fine"]}', "goal[0]"),
    ],
)
def test_a_lone_surrogate_is_a_422_naming_its_index(embedder_url: str, path: str, body: str, field: str) -> None:
    answer = httpx.post(embedder_url + path, content=body, headers={"content-type": "application/json"}, timeout=30)
    assert answer.status_code == 422, answer.text
    assert answer.json()["error"]["message"].startswith(f"{field}: not valid Unicode")


def test_bad_text_does_not_fail_anyone_else(embedder_url: str) -> None:
    bad = '{"texts": [' + LONE + "]}"

    def good(i: int) -> int:
        body = {"goal": "The pendulum is upright", "descriptions": [f"state number {i} of a concurrent client"]}
        return httpx.post(f"{embedder_url}/reward", json=body, timeout=60).status_code

    def poison(_: int) -> int:
        headers = {"content-type": "application/json"}
        return httpx.post(f"{embedder_url}/embed", content=bad, headers=headers, timeout=60).status_code

    with ThreadPoolExecutor(8) as pool:
        bad_codes = [pool.submit(poison, i) for i in range(5)]
        good_codes = list(pool.map(good, range(20)))
    assert good_codes == [200] * 20
    assert [f.result() for f in bad_codes] == [422] * 5
