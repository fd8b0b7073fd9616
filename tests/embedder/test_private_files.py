"""What the embedder stores of its clients (their specs and who registered them, the embedding store) is readable by
its own user only, whatever the umask it starts under: files 0600, new folders 0700. A real embedder process."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import httpx
from linguafluid.local import local_embedder

SPEC = {
    "goal": "The pendulum is upright",
    "template": {"format": "The angle is {a:.1f}", "quantities": {"a": "obs[0]"}},
}


def mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def test_spec_files_and_the_embedding_store_are_private(tmp_path: Path) -> None:
    specs, cache = tmp_path / "specs" / "new", tmp_path / "cache" / "new"
    before = os.umask(0o022)  # the common default: files 0644, folders 0755
    try:
        with local_embedder(
            "all-MiniLM-L6-v2", spec_dir=str(specs), cache_dir=str(cache), api_key="k", compile="false"
        ) as url:
            headers = {"Authorization": "Bearer k"}
            registered = httpx.post(f"{url}/v1/specs", json=SPEC, headers=headers, timeout=60)
            assert registered.status_code == 201, registered.text
            embedded = httpx.post(f"{url}/embed", json={"texts": ["a text to store"]}, headers=headers, timeout=60)
            assert embedded.status_code == 200, embedded.text
            files = sorted(p for p in [*specs.iterdir(), *cache.iterdir()] if p.is_file())
            assert {p.suffix for p in files} >= {".json", ".owner", ".sqlite3"}
            assert {p.name: oct(mode(p)) for p in files} == {p.name: "0o600" for p in files}
    finally:
        os.umask(before)
    assert mode(specs) == mode(cache) == 0o700
