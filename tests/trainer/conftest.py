"""A real embedder process (MiniLM) for the trainer's tests."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from linguafluid.local import local_embedder


@pytest.fixture(scope="session")
def embedder_url() -> Iterator[str]:
    with local_embedder("all-MiniLM-L6-v2", timeout=120) as url:
        yield url


@pytest.fixture(scope="session")
def mpnet_embedder_url() -> Iterator[str]:
    """The paper's model, for the checks whose verdict is about it."""
    with local_embedder("all-mpnet-base-v2", timeout=300) as url:
        yield url
