"""Clients of one embedder, each with an API key of its own (LF_EMBEDDER_API_KEYS_FILE): every key is admitted and
is a client of its own, for the spec quota (which survives a restart) and for the `cached` flags. The real app and
the real MiniLM model, over ASGI."""

from __future__ import annotations

from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from linguafluid.embedder.settings import EmbedderSettings

from tests.embedder.conftest import MINILM, ready_client

KEYS = ("key-of-a", "key-of-b", "key-of-c")


def _spec(goal: str) -> dict:
    return {"goal": goal, "template": {"format": "The state is at x = {x:.2f}", "quantities": {"x": "obs[0]"}}}


def _as(key: str) -> dict[str, str]:
    return {"Authorization": f"Bearer {key}"}


@pytest.fixture
def settings(tmp_path: Path) -> EmbedderSettings:
    keys = tmp_path / "keys.txt"
    keys.write_text("# one key per client\n" + "\n".join(KEYS) + "\n\n")
    return EmbedderSettings(
        models=MINILM, precision="fp32", api_keys_file=keys, spec_dir=tmp_path / "specs", max_specs_per_client=2
    )


def _registered(client: TestClient, key: str, goal: str) -> tuple[int, str]:
    answer = client.post("/v1/specs", json=_spec(goal), headers=_as(key))
    return answer.status_code, answer.json().get("error", {}).get("type", "")


def test_each_key_is_admitted_and_holds_its_own_spec_quota(settings: EmbedderSettings) -> None:
    client = ready_client(settings)
    try:
        body = {"goal": "x is zero", "descriptions": ["The state is at x = 0.00"]}
        assert client.post("/reward", json=body).status_code == 401
        assert client.post("/reward", json=body, headers=_as("not-a-key")).status_code == 401
        assert all(client.post("/reward", json=body, headers=_as(key)).status_code == 200 for key in KEYS)
        assert _registered(client, "key-of-a", "x is zero") == (201, "")
        assert _registered(client, "key-of-a", "x is one") == (201, "")
        assert _registered(client, "key-of-a", "x is two") == (507, "quota_exceeded")
        assert _registered(client, "key-of-a", "x is zero") == (200, "")  # already there: it costs nothing
        assert _registered(client, "key-of-b", "x is one") == (200, "")  # a's spec, for b too, and free
        assert _registered(client, "key-of-b", "x is two") == (201, "")  # b's own quota
    finally:
        client.__exit__(None, None, None)
    restarted = ready_client(settings)  # the counts are on disk beside the specs
    try:
        assert _registered(restarted, "key-of-a", "x is three") == (507, "quota_exceeded")
        assert _registered(restarted, "key-of-c", "x is three") == (201, "")
    finally:
        restarted.__exit__(None, None, None)


def test_a_key_is_one_client_however_its_header_is_spelled(settings: EmbedderSettings) -> None:
    """ "Bearer K", "bearer K", "BEARER K" and "Bearer  K" name one key: one quota, not four."""
    client = ready_client(settings)
    try:
        spellings = ["Bearer key-of-a", "bearer key-of-a", "BEARER key-of-a", "Bearer  key-of-a ", " Bearer key-of-a"]
        answers = [
            client.post("/v1/specs", json=_spec(f"x is {i}"), headers={"Authorization": spelling})
            for i, spelling in enumerate(spellings)
        ]
        assert [a.status_code for a in answers] == [201, 201, 507, 507, 507]  # the quota of 2, shared
        body = {"goal": "g", "descriptions": ["d"]}
        for header in ("Bearer", "Bearer ", "Basic key-of-a", "key-of-a"):  # no key, or not as a bearer key
            assert client.post("/reward", json=body, headers={"Authorization": header}).status_code == 401, header
    finally:
        client.__exit__(None, None, None)


def test_a_client_lists_its_own_specs_only(settings: EmbedderSettings) -> None:
    client = ready_client(settings)
    try:
        assert _registered(client, "key-of-a", "x is zero") == (201, "")
        assert _registered(client, "key-of-a", "x is one") == (201, "")
        assert _registered(client, "key-of-b", "x is two") == (201, "")
        assert _registered(client, "key-of-b", "x is zero") == (200, "")  # a's, registered again: still a's
        listed = {
            key: [record["spec"]["goal"] for record in client.get("/v1/specs", headers=_as(key)).json()["specs"]]
            for key in KEYS
        }
        assert {key: sorted(goals) for key, goals in listed.items()} == {
            "key-of-a": ["x is one", "x is zero"],
            "key-of-b": ["x is two"],
            "key-of-c": [],
        }
        a_spec = client.get("/v1/specs", headers=_as("key-of-a")).json()["specs"][0]["id"]
        assert client.get(f"/v1/specs/{a_spec}", headers=_as("key-of-c")).status_code == 200  # by id, for anyone
    finally:
        client.__exit__(None, None, None)


def test_cached_flags_are_per_key(settings: EmbedderSettings) -> None:
    client = ready_client(settings)
    try:
        body = {"goal": "x is zero", "descriptions": ["The state is at x = 0.42, told only to a"]}
        flags = [client.post("/reward", json=body, headers=_as(key)).json()["cached"] for key in KEYS[:2]]
        again = client.post("/reward", json=body, headers=_as("key-of-a")).json()["cached"]
    finally:
        client.__exit__(None, None, None)
    assert flags == [[False], [False]] and again == [True]


def test_a_missing_keys_file_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="no such file"):
        EmbedderSettings(models=MINILM, api_keys_file=tmp_path / "absent.txt")
