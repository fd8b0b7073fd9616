"""Shared test helpers: waiting for services; the LBM warm-up cache and the reward specs kept out of ~/.cache;
real embedder processes (MiniLM, and mpnet for the checks whose verdict is about the paper's model), started once
per session when a test asks for one."""

from __future__ import annotations

import os

# The CUDA kernels run on numba's CUDA simulator in the default tests (CI has no GPU); numba reads this once, when
# it is first imported, so it is set before anything imports it. A GPU run is bench/lbm_gpu.py's job.
os.environ.setdefault("NUMBA_ENABLE_CUDASIM", "1")
import time
from collections.abc import Callable, Iterator

import pytest
from linguafluid.local import local_embedder


def answers_200(url: str) -> bool:
    """Whether a GET of `url` answers 200 now (a service that is not up yet does not)."""
    import httpx

    try:
        return httpx.get(url, timeout=2).status_code == 200
    except httpx.HTTPError:
        return False


def wait_until(condition: Callable[[], bool], timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.05)
    pytest.fail(f"timed out after {timeout:.0f}s waiting for {what}")


def _session_dir(tmp_path_factory: pytest.TempPathFactory, variable: str, name: str) -> Iterator[str]:
    path = str(tmp_path_factory.mktemp(name))
    previous = os.environ.get(variable)
    os.environ[variable] = path
    yield path
    if previous is None:
        os.environ.pop(variable, None)
    else:
        os.environ[variable] = previous


@pytest.fixture(autouse=True, scope="session")
def lbm_cache_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    yield from _session_dir(tmp_path_factory, "LF_LBM_CACHE_DIR", "lbm-cache")


@pytest.fixture(autouse=True, scope="session")
def spec_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """Embedders started by the tests keep their reward specs here, not in ~/.cache."""
    yield from _session_dir(tmp_path_factory, "LF_EMBEDDER_SPEC_DIR", "specs")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """`make test` runs on pytest-xdist's workers with --dist loadgroup, where a group runs on one worker. Each file
    is a group of its own, so its module fixtures start once; the files that ask for the mpnet embedder form one
    group, so that (the largest) model loads in one worker only."""
    mpnet_files = {item.path for item in items if "mpnet_embedder_url" in getattr(item, "fixturenames", ())}
    for item in items:
        if not any(item.iter_markers("xdist_group")):
            group = "mpnet-embedder" if item.path in mpnet_files else item.nodeid.split("::")[0]
            item.add_marker(pytest.mark.xdist_group(group))


@pytest.fixture(scope="session")
def embedder_url() -> Iterator[str]:
    with local_embedder("all-MiniLM-L6-v2", timeout=120) as url:
        yield url


@pytest.fixture(scope="session")
def mpnet_embedder_url() -> Iterator[str]:
    """The paper's model, for the checks whose verdict is about it."""
    with local_embedder("all-mpnet-base-v2", timeout=300) as url:
        yield url
