"""The disk store failing under a running service: a full disk (a real 256 KiB tmpfs) costs the store, never a
request; a cache directory that cannot be used stops the service at start with one line naming the setting."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from linguafluid.local import EmbedderProcess

GOAL = "The pendulum is upright and still"


@pytest.fixture
def full_disk(tmp_path: Path) -> Iterator[Path]:
    """A 256 KiB tmpfs (the machines here run as root, and so does CI)."""
    mount = tmp_path / "tiny"
    mount.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(mount)], capture_output=True)
    assert done.returncode == 0, f"cannot mount a tmpfs (needs root): {done.stderr.decode()}"
    try:
        yield mount
    finally:
        subprocess.run(["umount", "-l", str(mount)], check=False)


def test_a_full_disk_degrades_the_store_and_every_request_is_served(full_disk: Path, tmp_path: Path) -> None:
    service = EmbedderProcess("all-MiniLM-L6-v2", cache_dir=str(full_disk / "cache"), log=tmp_path / "embedder.log")
    url = service.start(180)
    try:
        with httpx.Client(base_url=url, timeout=60) as http:
            statuses = []
            for batch in range(40):  # 40 x 64 new texts: about 4 MB of vectors for a 256 KiB disk
                texts = [f"batch {batch}: the pendulum is {i} degrees from upright" for i in range(64)]
                response = http.post("/reward", json={"goal": GOAL, "descriptions": texts})
                statuses.append(response.status_code)
                assert response.status_code != 200 or len(response.json()["rewards"]) == 64
            ready = http.get("/ready").json()
            metrics = http.get("/metrics").text
    finally:
        service.stop()
    assert set(statuses) == {200}, statuses
    assert ready["status"] == "ready" and ready["store"] == "degraded", ready
    assert "full" in ready["store_error"]  # SQLite's "database or disk is full", not a rollback error
    failures = [
        line for line in metrics.splitlines() if line.startswith('lf_embedder_store_failures_total{operation="write"}')
    ]
    assert failures and float(failures[0].split()[-1]) >= 1
    log = (tmp_path / "embedder.log").read_text()
    assert "cannot rollback" not in log and "embedding store write failed" in log


def test_an_unusable_cache_dir_stops_the_service_with_one_line_naming_the_setting(tmp_path: Path) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    command = [sys.executable, "-m", "linguafluid.embedder", "--models", "all-MiniLM-L6-v2"]
    done = subprocess.run(
        [*command, "--cache-dir", str(blocker / "cache"), "--port", "0"], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 1
    assert "LF_EMBEDDER_CACHE_DIR" in done.stderr and "Traceback" not in done.stderr, done.stderr[-1000:]
