"""Chaos: the embedder is killed (SIGKILL) in the middle of a semantic training run and started again 8 s later on
the same disk cache. The run must finish with real rewards in every rollout, and the restarted service must open
the store that the killed one was writing."""

from __future__ import annotations

import csv
import threading
import time
from pathlib import Path

import httpx
import pytest
import yaml
from linguafluid.local import EmbedderProcess
from linguafluid.trainer.train import TrainOptions, train

from tests.conftest import wait_until
from tests.trainer.tiny import tiny_config

ROOT = Path(__file__).resolve().parents[2]
ROLLOUT, ROLLOUTS = 128, 12
OUTAGE_S = 8.0


def raw_cosine_config(tmp_path: Path) -> Path:
    """The default pendulum template without its contrast: every reward is a plain cosine, well above zero, so a
    placeholder zero in any rollout would show. The retry budget covers the outage and a model load."""
    config = yaml.safe_load((ROOT / "configs" / "pendulum.yaml").read_text())
    config.pop("reward_transform")
    config["embedder"] = {"retry_for_s": 240}
    path = tmp_path / "pendulum-raw.yaml"
    path.write_text(yaml.safe_dump(config))
    return path


def rollout_rows(run_dir: Path) -> list[dict[str, str]]:
    progress = run_dir / "progress.csv"
    if not progress.exists():
        return []
    with progress.open() as file:
        return list(csv.DictReader(file))


@pytest.mark.timeout(900)
def test_training_survives_the_embedder_killed_and_restarted(tmp_path: Path, caplog) -> None:
    caplog.set_level("WARNING", logger="linguafluid.trainer")
    service = EmbedderProcess("all-MiniLM-L6-v2", cache_dir=str(tmp_path / "cache"), log=tmp_path / "embedder.log")
    service.start(180)
    options = TrainOptions(
        config_path=tiny_config(raw_cosine_config(tmp_path), tmp_path, n_steps=ROLLOUT),
        timesteps=ROLLOUT * ROLLOUTS,
        runs_dir=tmp_path / "runs",
        embedder_url=service.url,
        local=True,
        progress_bar=False,
        checkpoint_every=ROLLOUT * 4,
    )
    outcome: dict[str, object] = {}
    trainer = threading.Thread(target=lambda: outcome.update(run=train(options)), daemon=True)
    try:
        trainer.start()
        wait_until(lambda: any(len(rollout_rows(d)) >= 2 for d in (tmp_path / "runs").glob("*")), 300, "2 rollouts")
        service.kill()  # mid-run: the trainer is collecting its third rollout
        killed_at = time.monotonic()
        time.sleep(OUTAGE_S)
        service.start(180)
        restarted_after = time.monotonic() - killed_at
        trainer.join(timeout=600)
        assert not trainer.is_alive(), "the trainer hung after the embedder came back"
        metrics = httpx.get(f"{service.url}/metrics", timeout=10).text
    finally:
        service.stop()
    run = outcome["run"]
    assert isinstance(run, Path)
    rows = rollout_rows(run)
    assert len(rows) == ROLLOUTS
    rewards = [float(row["rollout/semantic_reward_mean"]) for row in rows]
    assert all(reward > 0.3 for reward in rewards), rewards  # raw cosines in every rollout, no placeholder zeros
    outage = [r.getMessage() for r in caplog.records if "embedder not answering" in r.getMessage()]
    assert outage, "the trainer never saw the embedder down: the kill did not land mid-run"
    assert restarted_after >= OUTAGE_S
    # the restarted service opened the store the killed one wrote: repeated sentences come from disk
    disk_hits = [line for line in metrics.splitlines() if 'tier="disk"' in line and not line.startswith("#")]
    assert disk_hits and any(float(line.split()[-1]) > 0 for line in disk_hits), disk_hits
