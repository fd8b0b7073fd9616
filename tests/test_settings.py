"""The shared `LF_*` settings: read when needed, validated, with their defaults."""

from __future__ import annotations

from pathlib import Path

import pytest
from linguafluid.bus.session import zenoh_config
from linguafluid.settings import LbmSettings, ModelStoreSettings, ZenohSettings
from linguafluid.trainer.options import TrainOptions
from pydantic import ValidationError


def test_zenoh_endpoints_and_mode_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("LF_ZENOH_CONNECT", " tcp/a:7447, ,tcp/b:7447")
    monkeypatch.delenv("LF_ZENOH_MODE", raising=False)
    settings = ZenohSettings()
    assert settings.connect_endpoints == ["tcp/a:7447", "tcp/b:7447"] and settings.listen_endpoints == []
    assert '"peer"' in zenoh_config().get_json("mode")  # two endpoints: peer by topology
    monkeypatch.setenv("LF_ZENOH_MODE", "broker")
    with pytest.raises(ValidationError, match="mode"):
        zenoh_config()


def test_paths_and_urls(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("LF_LBM_CACHE_DIR", str(tmp_path / "lbm"))
    assert LbmSettings().cache_dir == tmp_path / "lbm"
    monkeypatch.delenv("LF_MODEL_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert ModelStoreSettings().resolved_model_dir == tmp_path / "xdg" / "linguafluid" / "models"
    monkeypatch.setenv("LF_MODEL_DIR", str(tmp_path / "models"))
    assert ModelStoreSettings().resolved_model_dir == tmp_path / "models"
    monkeypatch.setenv("LF_EMBEDDER_URL", "http://embedder:8100")
    monkeypatch.setenv("LF_EMBEDDER_API_KEY", "k")
    monkeypatch.setenv("LF_RUNS_DIR", str(tmp_path / "runs"))
    settings = TrainOptions.from_environment()
    assert (settings.embedder_url, settings.embedder_api_key) == ("http://embedder:8100", "k")
    assert settings.runs_dir == tmp_path / "runs"
    assert TrainOptions.from_environment(runs_dir=tmp_path / "given").runs_dir == tmp_path / "given"  # given: on top
    (tmp_path / "key").write_text("from-file\n")
    monkeypatch.delenv("LF_EMBEDDER_API_KEY")
    monkeypatch.setenv("LF_EMBEDDER_API_KEY_FILE", str(tmp_path / "key"))
    assert TrainOptions.from_environment().embedder_api_key == "from-file"  # compose's secret, as a file


def test_the_workers_a_stack_started_are_the_trainers_of_their_task(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("LF_WORKERS", "pendulum/sim-pendulum-1, pendulum/sim-pendulum-2,controlgym.Burgers-v0/sim-gym")
    settings = TrainOptions.from_environment()
    assert settings.workers_of("pendulum") == ["sim-pendulum-1", "sim-pendulum-2"]
    assert settings.workers_of("controlgym.Burgers-v0") == ["sim-gym"]
    assert settings.workers_of("burgers") == []  # none started for it: the trainer discovers its workers
    monkeypatch.delenv("LF_WORKERS")
    assert TrainOptions.from_environment().workers_of("pendulum") == []
