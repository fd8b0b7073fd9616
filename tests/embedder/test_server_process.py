"""The embedder as users run it: `python -m linguafluid.embedder`, real uvicorn, real HTTP, a real restart."""

from __future__ import annotations

import signal
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx
from linguafluid.local import EmbedderProcess, free_port

GOAL = "The state is at angle = 0.00, theta_dot = 0.00"


@contextmanager
def embedder_process(cache_dir: Path, port: int) -> Iterator[str]:
    log = cache_dir / "embedder.log"
    log.write_bytes(b"")
    service = EmbedderProcess("all-MiniLM-L6-v2", port=port, log=log, cache_dir=str(cache_dir))
    try:
        yield service.start(120)
    finally:
        status = service.stop()
        # uvicorn shuts down gracefully, then re-raises SIGTERM so the exit status tells how it ended
        assert status in (0, -signal.SIGTERM)
        assert b"Application shutdown complete" in log.read_bytes()


def test_rewards_over_http_and_warm_start_after_restart(tmp_path: Path) -> None:
    descriptions = [f"The state is at angle = {a / 10:.2f}, theta_dot = 1.00" for a in range(-5, 6)]
    port = free_port()
    with embedder_process(tmp_path, port) as url:
        first = httpx.post(f"{url}/reward", json={"goal": GOAL, "descriptions": descriptions}).json()
        assert first["cached"] == [False] * len(descriptions)
    with embedder_process(tmp_path, port) as url:
        second = httpx.post(f"{url}/reward", json={"goal": GOAL, "descriptions": descriptions}).json()
        metrics = httpx.get(f"{url}/metrics").text
        third = httpx.post(f"{url}/reward", json={"goal": GOAL, "descriptions": descriptions}).json()
    # served from the disk store; `cached` says so only once this service has seen the client ask
    assert f'tier="disk"}} {len(descriptions) + 1}.0' in metrics  # the descriptions and the goal
    assert second["cached"] == [False] * len(descriptions) and third["cached"] == [True] * len(descriptions)
    assert second["rewards"] == first["rewards"]  # the same vectors: bit-identical rewards
    assert 'tier="disk"' in metrics
