"""Keep the LBM warm-up cache of a test run out of the user's ~/.cache."""

from __future__ import annotations

import os
from collections.abc import Iterator

import pytest


@pytest.fixture(autouse=True, scope="session")
def lbm_cache_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    path = str(tmp_path_factory.mktemp("lbm-cache"))
    previous = os.environ.get("LF_LBM_CACHE_DIR")
    os.environ["LF_LBM_CACHE_DIR"] = path
    yield path
    if previous is None:
        os.environ.pop("LF_LBM_CACHE_DIR", None)
    else:
        os.environ["LF_LBM_CACHE_DIR"] = previous
