"""`POST /v1/proposals` over real HTTP against a real embedder process (MiniLM): ranked candidate specs from
CartPole's rollouts, the winner registered and checked by its id, and bad input refused with a 4xx naming it."""

from __future__ import annotations

import gymnasium as gym
import httpx
import pytest
from linguafluid.trainer.prompts.sampling import rollout_states

POLE = {"name": "pole_angle", "expression": "obs[2] * 57.29578", "target": 0.0}


@pytest.fixture(scope="module")
def cartpole() -> dict:
    samples = rollout_states(lambda: gym.make("CartPole-v1"), 300, policies=("random", "held"), seed=0)
    return {
        "observations": [s.obs.astype(float).tolist() for s in samples],
        # the proxy a client brings: how upright the pole is (CartPole's own reward is +1 whatever the state)
        "physical_rewards": [-abs(float(s.obs[2])) for s in samples],
        "terminal": [s.terminated for s in samples],
    }


def test_proposals_are_ranked_judged_and_registrable_by_their_ids(embedder_url: str, cartpole: dict) -> None:
    body = {"goal": "The pole stands upright", "quantities": [POLE], "termination": "failure", **cartpole}
    with httpx.Client(base_url=embedder_url, timeout=120) as http:
        answer = http.post("/v1/proposals", json=body)
        assert answer.status_code == 200, answer.text
        result = answer.json()
        proposals = result["proposals"]
        assert result["termination"] == "failure" and len(proposals) == 39
        assert [p["rank"] for p in proposals] == list(range(1, 40))
        best = proposals[0]
        assert best["verdict"] == "ok" and best["kendall_tau"] > 0.5
        assert all("quits" not in p["verdict"] for p in proposals)  # every candidate shifted where it needed to
        keys = [p["kendall_tau_a"] for p in proposals if p["verdict"] == "ok"]
        assert keys == sorted(keys, reverse=True)
        registered = http.post("/v1/specs", json=best["spec"])
        assert registered.status_code in (200, 201) and registered.json()["id"] == best["id"]
        check = {**cartpole, "termination": "failure"}
        judged = http.post(f"/v1/specs/{best['id']}/check", json=check).json()
        assert judged["verdict"] == "ok" and judged["suggested_shift"] == 0.0
        assert min(judged["rewards"]) >= 0.0
        # the same spec without its shift quits, and /check says by how much to shift it
        unshifted = {**best["spec"], "transform": {**best["spec"]["transform"], "shift": 0.0}}
        bare = http.post("/v1/specs", json=unshifted).json()["id"]
        judged = http.post(f"/v1/specs/{bare}/check", json=check).json()
        if min(judged["rewards"]) < 0:
            assert "quits" in judged["verdict"] and judged["suggested_shift"] > 0


@pytest.mark.parametrize(
    ("change", "status", "names"),
    [
        ({"physical_rewards": [0.0, 1.0]}, 422, "physical_rewards"),
        ({"quantities": [{"name": "two words", "expression": "obs[0]"}]}, 422, "quantities.0.name"),
        ({"quantities": [{"name": "far", "expression": "obs[40]"}]}, 422, "IndexError"),
        ({"quantities": [{"name": "flat", "expression": "obs[0] * 0"}]}, 422, "one value"),
        ({"quantities": [POLE] * 5}, 422, "quantities"),
        ({"terminal": [True]}, 422, "terminal"),
        ({"termination": "sometimes"}, 422, "termination"),
        ({"goal": ""}, 422, "goal"),
    ],
)
def test_bad_proposal_requests_get_a_4xx_naming_the_field(
    embedder_url: str, cartpole: dict, change: dict, status: int, names: str
) -> None:
    body = {"goal": "The pole stands upright", "quantities": [POLE], **cartpole, **change}
    answer = httpx.post(f"{embedder_url}/v1/proposals", json=body, timeout=60)
    assert answer.status_code == status, answer.text
    assert names in answer.json()["error"]["message"]


def test_a_body_that_is_not_json_or_too_large_is_refused(embedder_url: str) -> None:
    answer = httpx.post(f"{embedder_url}/v1/proposals", content=b"{not json", timeout=30)
    assert answer.status_code == 400
    rows = {"goal": "g", "observations": [[0.0, float(i)] for i in range(1025)], "physical_rewards": [0.0] * 1025}
    answer = httpx.post(f"{embedder_url}/v1/proposals", json=rows, timeout=30)
    assert answer.status_code == 413 and "limit 1024" in answer.json()["error"]["message"]
    assert httpx.get(f"{embedder_url}/health", timeout=5).status_code == 200  # and it kept serving


def test_every_name_length_the_schema_admits_gets_proposals_not_a_5xx(embedder_url: str, cartpole: dict) -> None:
    """The request admits names of 1-64 characters; the fields named after them (`<name>_words_value`) must fit a
    template's 64-character keys; two names alike in their first 52 characters are one 422."""
    small = {key: value[:40] for key, value in cartpole.items()}
    with httpx.Client(base_url=embedder_url, timeout=120) as http:
        for length in (1, 2, 32, *range(48, 65)):  # the limits, and every length where the suffixes meet them
            quantity = {**POLE, "name": "p" * length}
            answer = http.post(
                "/v1/proposals", json={"goal": "The pole stands upright", "quantities": [quantity], **small}
            )
            assert answer.status_code == 200, (length, answer.text[:300])
        twins = [{**POLE, "name": "p" * 60 + suffix} for suffix in ("a", "b")]
        answer = http.post("/v1/proposals", json={"goal": "The pole stands upright", "quantities": twins, **small})
        assert answer.status_code == 422 and "first 52 characters" in answer.text
