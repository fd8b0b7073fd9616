from __future__ import annotations

from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient
from linguafluid.embedder.app import create_app
from linguafluid.embedder.settings import EmbedderSettings

from tests.conftest import wait_until

MINILM = "all-MiniLM-L6-v2"


def ready_client(settings: EmbedderSettings, **factory: object) -> TestClient:
    client = TestClient(create_app(settings, **factory))
    client.__enter__()
    wait_until(lambda: client.get("/ready").status_code == 200, 120, "the embedder to load its model")
    return client


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    """The real app with the real MiniLM model, in fp32 so results compare with plain sentence-transformers."""
    test_client = ready_client(EmbedderSettings(models=MINILM, precision="fp32", max_texts=64, max_chars=200))
    yield test_client
    test_client.__exit__(None, None, None)
