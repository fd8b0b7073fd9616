"""Two embedder replicas, each with its own spec folder, and a client that holds both URLs: one replica killed
(SIGKILL) mid-use, the client carries on with the other, registering again there the specs it holds."""

from __future__ import annotations

import logging
import threading
from collections.abc import Iterator
from pathlib import Path

import httpx
import numpy as np
import pytest
import yaml
from linguafluid.client import RewardClient, RewardRequestError
from linguafluid.local import EmbedderProcess, free_port
from linguafluid.spec import RewardSpec
from linguafluid.trainer.train import TrainOptions, train

from tests.conftest import wait_until
from tests.trainer.test_chaos import raw_cosine_config, rollout_rows
from tests.trainer.tiny import tiny_config

ROOT = Path(__file__).resolve().parents[2]
ROLLOUT, ROLLOUTS = 128, 8


@pytest.fixture
def replicas(tmp_path: Path) -> Iterator[list[EmbedderProcess]]:
    services = [
        EmbedderProcess(
            "all-MiniLM-L6-v2",
            spec_dir=str(tmp_path / f"specs-{name}"),  # a folder of its own, as a replica on another host has
            cache_dir=str(tmp_path / f"cache-{name}"),
            log=tmp_path / f"embedder-{name}.log",
        )
        for name in ("a", "b")
    ]
    try:
        for service in services:
            service.start(180)
        yield services
    finally:
        for service in services:
            service.stop()


def _pendulum_spec() -> RewardSpec:
    config = yaml.safe_load((ROOT / "configs" / "pendulum.yaml").read_text())
    return RewardSpec.from_config({**config, "model": "all-MiniLM-L6-v2"})


def test_replica_urls_from_a_list_or_commas(monkeypatch: pytest.MonkeyPatch) -> None:
    assert RewardClient("http://a:8100/, http://b:8101").urls == ["http://a:8100", "http://b:8101"]
    assert RewardClient(["http://a:8100", "http://a:8100"]).urls == ["http://a:8100"]
    monkeypatch.setenv("LF_EMBEDDER_URL", "http://a:8100,http://b:8101")
    client = RewardClient()
    assert client.urls == ["http://a:8100", "http://b:8101"] and client.url == "http://a:8100"
    with pytest.raises(ValueError, match="no embedder URL"):
        RewardClient(" , ")


def test_a_killed_replica_fails_over_and_the_spec_is_registered_again(
    replicas: list[EmbedderProcess], caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.INFO, logger="linguafluid.client")
    first, second = replicas
    observations = np.random.default_rng(0).uniform(-1, 1, (64, 3))
    with RewardClient([first.url, second.url], retry_for_s=30) as client:
        spec_id = client.register(_pendulum_spec())
        before = client.score(spec_id, observations)
        cosines_before = client.rewards("The pendulum is upright", before.sentences)
        assert client.url == first.url and client.failovers == 0
        assert spec_id not in {record["id"] for record in httpx.get(f"{second.url}/v1/specs").json()["specs"]}
        first.kill()
        after = client.score(spec_id, observations)  # on the second, which did not know the spec
        assert client.url == second.url and client.failovers == 1
        assert after.sentences == before.sentences
        np.testing.assert_array_equal(after.rewards, before.rewards)  # the same model on the same machine
        np.testing.assert_array_equal(client.rewards("The pendulum is upright", before.sentences), cosines_before)
        assert spec_id in {record["id"] for record in httpx.get(f"{second.url}/v1/specs").json()["specs"]}
    assert any("registering it there again" in record.getMessage() for record in caplog.records)
    with RewardClient([f"http://127.0.0.1:{free_port()}", second.url]) as stranger:  # it never registered it
        with pytest.raises(RewardRequestError, match="404"):
            stranger.score("rs-" + "0" * 24, observations)
        assert stranger.url == second.url  # the dead first replica was passed over at once


@pytest.mark.timeout(900)
def test_training_finishes_when_a_replica_is_killed(replicas: list[EmbedderProcess], tmp_path: Path) -> None:
    """A semantic run on two replicas (LF_EMBEDDER_URL-style, commas): the first is killed after two rollouts and
    never comes back. The run finishes every rollout, each with raw cosines (no placeholder zero stands in), and
    the second replica scored the rest."""
    first, second = replicas
    options = TrainOptions(  # raw cosines, all well above zero: a made-up 0 would show
        config_path=tiny_config(raw_cosine_config(tmp_path), tmp_path, n_steps=ROLLOUT),
        timesteps=ROLLOUT * ROLLOUTS,
        runs_dir=tmp_path / "runs",
        embedder_url=f"{first.url},{second.url}",
        local=True,
        progress_bar=False,
    )
    outcome: dict[str, object] = {}
    trainer = threading.Thread(target=lambda: outcome.update(run=train(options)), daemon=True)
    trainer.start()
    wait_until(lambda: any(len(rollout_rows(d)) >= 2 for d in (tmp_path / "runs").glob("*")), 300, "2 rollouts")
    first.kill()
    trainer.join(timeout=600)
    assert not trainer.is_alive(), "the trainer hung with one replica left"
    run = outcome["run"]
    assert isinstance(run, Path)
    rows = rollout_rows(run)
    assert len(rows) == ROLLOUTS
    rewards = [float(row["rollout/semantic_reward_mean"]) for row in rows]
    assert all(reward > 0.3 for reward in rewards), rewards
    metrics = httpx.get(f"{second.url}/metrics", timeout=10).text
    scored = 'lf_embedder_requests_total{path="/v1/specs/{id}/rewards"'  # the trainer scores by its config's spec
    served = [line for line in metrics.splitlines() if line.startswith(scored)]
    assert sum(float(line.split()[-1]) for line in served if 'status="200"' in line) > 0, served
