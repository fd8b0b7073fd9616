"""Readiness and encoder failures: a fake encoder stands in where the point is the service's reaction."""

from __future__ import annotations

import threading

import numpy as np
from linguafluid.embedder.settings import EmbedderSettings
from linguafluid.proto.rest import EncoderInfo

from tests.embedder.conftest import ready_client


class ScriptedEncoder:
    """Deterministic vectors, and a switch to make the forward pass fail."""

    def __init__(self, name: str) -> None:
        self.info = EncoderInfo(name=name, source="scripted", dim=4, dtype="fp32", device="cpu", max_tokens=8)
        self.fail = False

    def encode(self, texts: list[str]) -> np.ndarray:
        if self.fail:
            raise RuntimeError("device lost")
        vectors = np.array([[len(t), 1.0, 0.0, 0.0] for t in texts], dtype=np.float32)
        return vectors / np.linalg.norm(vectors, axis=1, keepdims=True)

    def count_tokens(self, texts: list[str]) -> int:
        return sum(len(t.split()) for t in texts)


def test_encoder_failure_is_a_503_and_the_service_recovers() -> None:
    encoders: list[ScriptedEncoder] = []

    def factory(name: str, source: str, settings: EmbedderSettings) -> ScriptedEncoder:
        encoders.append(ScriptedEncoder(name))
        return encoders[-1]

    client = ready_client(EmbedderSettings(models="scripted-model"), encoder_factory=factory)
    try:
        encoders[0].fail = True
        response = client.post("/reward", json={"goal": "g", "descriptions": ["never seen"]})
        assert response.status_code == 503 and response.json()["error"]["type"] == "encoder_failed"
        encoders[0].fail = False
        response = client.post("/reward", json={"goal": "g", "descriptions": ["never seen"]})
        assert response.status_code == 200 and response.json()["cached"] == [False]
    finally:
        client.__exit__(None, None, None)


def test_not_ready_while_loading_and_load_failure_is_reported() -> None:
    release = threading.Event()

    def slow_factory(name: str, source: str, settings: EmbedderSettings) -> ScriptedEncoder:
        release.wait(10)
        raise OSError("weights are corrupt")

    from fastapi.testclient import TestClient
    from linguafluid.embedder.app import create_app

    with TestClient(create_app(EmbedderSettings(models="broken"), slow_factory)) as client:
        assert client.get("/health").status_code == 200
        loading = client.get("/ready")
        assert loading.status_code == 503 and loading.json()["error"]["type"] == "not_ready"
        busy = client.post("/reward", json={"goal": "g", "descriptions": ["d"]})
        assert busy.status_code == 503 and busy.headers["retry-after"]
        release.set()
        for _ in range(200):
            failed = client.get("/ready")
            if failed.json()["error"]["type"] == "load_failed":
                break
            threading.Event().wait(0.02)
        assert failed.status_code == 503 and "weights are corrupt" in failed.json()["error"]["message"]
        answer = client.post("/reward", json={"goal": "g", "descriptions": ["d"]})
        assert answer.status_code == 503 and "weights are corrupt" in answer.json()["error"]["message"]


def test_a_full_queue_is_a_429_and_nothing_is_lost() -> None:
    import time
    from concurrent.futures import ThreadPoolExecutor

    class SlowEncoder(ScriptedEncoder):
        def encode(self, texts: list[str]) -> np.ndarray:
            time.sleep(0.5)
            return super().encode(texts)

    client = ready_client(
        EmbedderSettings(models="slow", max_queue=2, max_wait_ms=0),
        encoder_factory=lambda name, source, settings: SlowEncoder(name),
    )
    try:
        with ThreadPoolExecutor(2) as pool:
            busy = pool.submit(client.post, "/reward", json={"goal": "g", "descriptions": ["first"]})
            time.sleep(0.1)  # "g" and "first" are in the forward pass now
            crowded = client.post("/reward", json={"goal": "g", "descriptions": ["a", "b", "c"]})
            assert crowded.status_code == 429 and crowded.json()["error"]["type"] == "overloaded"
            assert crowded.headers["retry-after"]
            assert busy.result().status_code == 200
        retried = client.post("/reward", json={"goal": "g", "descriptions": ["a", "b"]})
        assert retried.status_code == 200 and len(retried.json()["rewards"]) == 2
    finally:
        client.__exit__(None, None, None)
