"""The embedder's HTTP contract, against the real app and the real MiniLM model."""

from __future__ import annotations

import base64
import re
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient
from linguafluid.embedder.models import resolve_model
from linguafluid.embedder.openapi import NOT_BLANK
from linguafluid.embedder.settings import EmbedderSettings
from linguafluid.spec import RewardSpec
from sentence_transformers import SentenceTransformer

from tests.embedder.conftest import MINILM, ready_client

ROOT = Path(__file__).resolve().parents[2]

GOAL = "The state is at angle = 0.00, theta_dot = 0.00"
DESCRIPTIONS = [
    "The state is at angle = 0.05, theta_dot = -0.10",
    "The state is at angle = 1.20, theta_dot = 4.00",
    "The state is at angle = -3.10, theta_dot = 7.90",
    "A completely unrelated sentence about cooking pasta",
]


@pytest.fixture(scope="module")
def reference() -> SentenceTransformer:
    return SentenceTransformer(resolve_model(MINILM), device="cpu")


def assert_error(response, status: int, type_: str) -> None:
    assert response.status_code == status, response.text
    body = response.json()
    assert set(body) == {"error"} and set(body["error"]) == {"type", "message"}
    assert body["error"]["type"] == type_
    assert body["error"]["message"]


def test_reward_matches_in_process_cosine(client: TestClient, reference: SentenceTransformer) -> None:
    response = client.post("/reward", json={"goal": GOAL, "descriptions": DESCRIPTIONS})
    assert response.status_code == 200, response.text
    body = response.json()
    assert body["model"] == MINILM
    vectors = reference.encode([GOAL, *DESCRIPTIONS], normalize_embeddings=True)
    expected = vectors[1:] @ vectors[0]
    np.testing.assert_allclose(body["rewards"], expected, atol=1e-3)
    # the near-goal state scores above the far one, which scores above an unrelated sentence
    assert body["rewards"][0] > body["rewards"][1] > body["rewards"][3]


def test_repeat_is_served_from_cache(client: TestClient) -> None:
    descriptions = [
        "The state is at angle = 2.22, theta_dot = 3.33",
        "The state is at angle = 2.22, theta_dot = 3.34",
    ]
    first = client.post("/reward", json={"goal": GOAL, "descriptions": descriptions}).json()
    second = client.post("/reward", json={"goal": GOAL, "descriptions": [descriptions[1], descriptions[0]]}).json()
    assert first["cached"] == [False, False]
    assert second["cached"] == [True, True]
    assert second["rewards"] == [first["rewards"][1], first["rewards"][0]]
    metrics = client.get("/metrics").text
    assert 'lf_embedder_cache_hits_total{model="all-MiniLM-L6-v2",tier="memory"}' in metrics


def test_duplicate_descriptions_in_one_request(client: TestClient) -> None:
    text = "The state is at angle = 0.77, theta_dot = 0.11"
    body = client.post("/reward", json={"goal": GOAL, "descriptions": [text, text, text]}).json()
    assert len(body["rewards"]) == 3 and len(set(body["rewards"])) == 1


def test_embed_returns_unit_vectors(client: TestClient, reference: SentenceTransformer) -> None:
    body = client.post("/embed", json={"texts": DESCRIPTIONS[:2]}).json()
    vectors = np.array(body["embeddings"])
    assert body["dim"] == 384 and vectors.shape == (2, 384)
    np.testing.assert_allclose(np.linalg.norm(vectors, axis=1), 1.0, atol=1e-5)
    np.testing.assert_allclose(vectors, reference.encode(DESCRIPTIONS[:2], normalize_embeddings=True), atol=1e-3)


def test_openai_embeddings_float_and_base64(client: TestClient) -> None:
    plain = client.post("/v1/embeddings", json={"model": MINILM, "input": DESCRIPTIONS[:2]}).json()
    assert plain["object"] == "list" and plain["model"] == MINILM
    assert [item["index"] for item in plain["data"]] == [0, 1]
    assert plain["usage"]["prompt_tokens"] > 10 and plain["usage"]["total_tokens"] == plain["usage"]["prompt_tokens"]
    packed = client.post(
        "/v1/embeddings", json={"model": MINILM, "input": DESCRIPTIONS[0], "encoding_format": "base64"}
    ).json()
    decoded = np.frombuffer(base64.b64decode(packed["data"][0]["embedding"]), dtype="<f4")
    np.testing.assert_allclose(decoded, plain["data"][0]["embedding"], atol=1e-7)


def test_ops_endpoints(client: TestClient) -> None:
    assert client.get("/health").json() == {"status": "ok"}
    assert client.get("/ready").json() == {"status": "ready", "models": [MINILM], "store": "off"}
    (info,) = client.get("/models").json()["models"]
    assert info == {
        "name": MINILM,
        "source": resolve_model(MINILM),  # the provisioned folder it was loaded from
        "dim": 384,
        "dtype": "fp32",
        "device": "cpu",
        "max_tokens": 256,
        "default": True,
    }
    client.post("/reward", json={"goal": GOAL, "descriptions": ["fills the batch histogram"]})
    metrics = client.get("/metrics").text
    for family in (
        "lf_embedder_requests_total",
        "lf_embedder_request_latency_seconds_bucket",
        "lf_embedder_batch_size_bucket",
        "lf_embedder_cache_misses_total",
        "lf_embedder_queue_depth",
    ):
        assert family in metrics, family


@pytest.mark.parametrize(
    ("payload", "status", "type_"),
    [
        ({"goal": GOAL, "descriptions": []}, 422, "invalid_request"),
        ({"goal": GOAL, "descriptions": [""]}, 422, "invalid_request"),
        ({"goal": GOAL, "descriptions": ["   "]}, 422, "invalid_request"),
        ({"goal": "", "descriptions": ["fine"]}, 422, "invalid_request"),
        ({"goal": GOAL, "descriptions": [3.5]}, 422, "invalid_request"),
        ({"goal": GOAL, "descriptions": "not a list"}, 422, "invalid_request"),
        ({"goal": GOAL}, 422, "invalid_request"),
        ({"goal": GOAL, "descriptions": ["ok"], "unexpected": 1}, 422, "invalid_request"),
        ({"goal": GOAL, "descriptions": ["x" * 201]}, 422, "invalid_request"),
        ({"goal": GOAL, "descriptions": ["t"] * 65}, 413, "payload_too_large"),
        ({"goal": GOAL, "descriptions": ["ok"], "model": "all-mpnet-base-v3"}, 404, "model_not_found"),
        ({"goal": GOAL, "descriptions": ["ok"], "model": "/etc"}, 404, "model_not_found"),
    ],
)
def test_reward_rejects_bad_input(client: TestClient, payload: dict, status: int, type_: str) -> None:
    assert_error(client.post("/reward", json=payload), status, type_)


def test_other_bad_requests(client: TestClient) -> None:
    headers = {"content-type": "application/json"}
    assert_error(client.post("/reward", content=b"{not json", headers=headers), 400, "bad_request")
    assert_error(client.post("/embed", json={"texts": [None]}), 422, "invalid_request")
    assert_error(client.post("/v1/embeddings", json={"input": [1, 2, 3]}), 422, "invalid_request")
    assert_error(client.post("/v1/embeddings", json={"input": []}), 422, "invalid_request")
    assert_error(client.post("/v1/embeddings", json={"input": "a", "dimensions": 385}), 422, "invalid_request")
    assert_error(client.get("/reward"), 405, "method_not_allowed")
    assert_error(client.get("/no/such/route"), 404, "not_found")
    # after all that, the service still serves
    assert client.post("/reward", json={"goal": GOAL, "descriptions": ["still fine"]}).status_code == 200


def test_body_size_limit() -> None:
    settings = EmbedderSettings(models=MINILM, max_body_bytes=2048, precision="fp32")
    client = ready_client(settings)
    try:
        big = {"goal": GOAL, "descriptions": ["word " * 100] * 10}
        assert_error(client.post("/reward", json=big), 413, "payload_too_large")

        def chunks():  # no Content-Length: the streamed body is counted
            for _ in range(10):
                yield b" " * 1000

        assert_error(
            client.post("/reward", content=chunks(), headers={"content-type": "application/json"}),
            413,
            "payload_too_large",
        )
        assert client.post("/reward", json={"goal": GOAL, "descriptions": ["small"]}).status_code == 200
    finally:
        client.__exit__(None, None, None)


def test_api_key() -> None:
    client = ready_client(EmbedderSettings(models=MINILM, api_key="s3cret", precision="fp32"))
    try:
        payload = {"goal": GOAL, "descriptions": ["ok"]}
        assert_error(client.post("/reward", json=payload), 401, "unauthorized")
        assert_error(
            client.post("/reward", json=payload, headers={"Authorization": "Bearer wrong"}),
            401,
            "unauthorized",
        )
        assert_error(client.get("/models"), 401, "unauthorized")
        good = client.post("/reward", json=payload, headers={"Authorization": "Bearer s3cret"})
        assert good.status_code == 200
        spec = RewardSpec.from_file(ROOT / "configs" / "pendulum.yaml").model_dump(exclude_none=True)
        assert_error(client.post("/v1/specs", json=spec), 401, "unauthorized")
        assert_error(client.get("/v1/specs"), 401, "unauthorized")
        key = {"Authorization": "Bearer s3cret"}
        spec_id = client.post("/v1/specs", json=spec, headers=key).json()["id"]
        assert_error(client.get(f"/v1/specs/{spec_id}"), 401, "unauthorized")
        assert_error(
            client.post(f"/v1/specs/{spec_id}/rewards", json={"observations": [[1.0, 0.0, 0.0]]}), 401, "unauthorized"
        )
        assert (
            client.post(
                f"/v1/specs/{spec_id}/rewards", json={"observations": [[1.0, 0.0, 0.0]]}, headers=key
            ).status_code
            == 200
        )
        assert client.get("/health").status_code == 200 and client.get("/ready").status_code == 200  # probes: open
        for path in ("/metrics", "/openapi.json"):  # all else behind the key
            assert_error(client.get(path), 401, "unauthorized")
            assert client.get(path, headers=key).status_code == 200, path
        for path in ("/docs", "/redoc"):  # pages that load scripts from a CDN: not served
            assert client.get(path, headers=key).status_code == 404, path
        broken = client.post("/reward", content=b'{"goal": ', headers={"content-type": "application/json"})
        assert_error(broken, 401, "unauthorized")  # the key first: a body is not parsed for a stranger
        assert broken.headers["www-authenticate"] == "Bearer"
    finally:
        client.__exit__(None, None, None)


def test_two_models_served_side_by_side(client: TestClient) -> None:
    """A request may name any loaded model; the first configured one is the default; name=spec renames."""
    both = ready_client(EmbedderSettings(models=f"{MINILM},local-mini={resolve_model(MINILM)}", precision="fp32"))
    try:
        names = [m["name"] for m in both.get("/models").json()["models"]]
        assert names == [MINILM, "local-mini"]
        chosen = both.post("/reward", json={"goal": GOAL, "descriptions": ["ok"], "model": "local-mini"}).json()
        default = both.post("/reward", json={"goal": GOAL, "descriptions": ["ok"]}).json()
        assert chosen["model"] == "local-mini" and default["model"] == MINILM
        assert chosen["rewards"] == pytest.approx(default["rewards"], abs=1e-6)
    finally:
        both.__exit__(None, None, None)


def test_same_name_twice_is_a_configuration_error() -> None:
    with pytest.raises(ValueError, match="two models under one name"):
        EmbedderSettings(models=f"{MINILM},{resolve_model(MINILM)}")


def test_openapi_documents_what_the_service_enforces(client: TestClient) -> None:
    schema = client.get("/openapi.json").json()
    settings = client.app.state.embedder.settings
    for path in ("/reward", "/embed", "/v1/embeddings"):
        assert {"400", "413", "422", "429", "503"} <= set(schema["paths"][path]["post"]["responses"])
    reward = schema["components"]["schemas"]["RewardRequest"]["properties"]
    assert reward["descriptions"]["maxItems"] == settings.max_texts
    assert reward["descriptions"]["items"]["maxLength"] == settings.max_chars
    assert reward["goal"]["maxLength"] == settings.max_chars and reward["goal"]["pattern"] == NOT_BLANK
    openai_input = schema["components"]["schemas"]["OpenAIEmbeddingsRequest"]["properties"]["input"]
    assert all("maxLength" in option or "maxItems" in option for option in openai_input["anyOf"])
    dimensions = schema["components"]["schemas"]["OpenAIEmbeddingsRequest"]["properties"]["dimensions"]
    assert {"type": "integer", "exclusiveMinimum": 0, "maximum": 384} in dimensions["anyOf"]
    # the not-blank pattern means what the service's blank check means, Python's whitespace included
    assert [bool(re.search(NOT_BLANK, t)) for t in ("a", " \t", "\x1d", "\u3000", "\ufeff")] == [
        True,
        False,
        False,
        False,
        True,
    ]


def test_openai_dimensions_shorten_to_unit_vectors(client: TestClient) -> None:
    full = client.post("/v1/embeddings", json={"input": "The pendulum is upright"}).json()["data"][0]["embedding"]
    short = client.post("/v1/embeddings", json={"input": "The pendulum is upright", "dimensions": 64}).json()
    vector = np.array(short["data"][0]["embedding"])
    assert vector.shape == (64,)
    np.testing.assert_allclose(np.linalg.norm(vector), 1.0, atol=1e-5)
    np.testing.assert_allclose(vector, np.array(full[:64]) / np.linalg.norm(full[:64]), atol=1e-6)
