"""The run folder's records: run.json as a `RunRecord`; eval.json and report.json as strict JSON (NaN is null)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from linguafluid.trainer.records import EvalRecord, RecordError, RunRecord, write_json


def test_non_finite_numbers_become_null_at_any_depth(tmp_path: Path) -> None:
    record = {"tau": math.nan, "taus": [0.5, math.nan], "nested": {"inf": -math.inf, "pair": (1.0, math.nan)}, "n": 3}
    write_json(tmp_path / "r.json", record)
    text = (tmp_path / "r.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    loaded = json.loads(text, parse_constant=lambda name: (_ for _ in ()).throw(ValueError(name)))
    assert loaded == {"tau": None, "taus": [0.5, None], "nested": {"inf": None, "pair": [1.0, None]}, "n": 3}


ROOT = Path(__file__).resolve().parents[2]


def test_every_committed_run_record_reads_as_a_run_record() -> None:
    folders = sorted(p.parent for p in (ROOT / "docs" / "results").rglob("run.json"))
    assert len(folders) >= 40
    for folder in folders:
        raw = json.loads((folder / "run.json").read_text())
        record = RunRecord.read(folder)
        assert (record.task, record.reward, record.seed, record.timesteps) == (
            raw["task"],
            raw["reward"],
            raw["seed"],
            raw.get("timesteps", 0),
        ), folder


def test_a_resumed_run_adds_its_sessions(tmp_path: Path) -> None:
    RunRecord(task="pendulum", reward="semantic", seed=3, local=True).write(tmp_path)
    first = RunRecord.read(tmp_path).after_session(1000, 10.0, 0.5, True)
    first.write(tmp_path)
    second = RunRecord.read(tmp_path).after_session(3000, 40.0, None, True)
    second.write(tmp_path)
    record = RunRecord.read(tmp_path)
    assert (record.timesteps, record.wall_time_s, record.env_steps_per_s) == (3000, 50.0, 50.0)
    assert record.embedder_cache_hit_rate is None and record.finished is not None and record.local is True
    assert "embedder_cache_hit_rate" not in json.loads((tmp_path / "run.json").read_text())  # none: left out


def test_every_committed_eval_record_reads_as_an_eval_record_and_writes_back_alike(tmp_path: Path) -> None:
    paths = sorted((ROOT / "docs" / "results").rglob("eval*.json"))
    assert len(paths) >= 50
    for path in paths:
        record = EvalRecord.read(path)
        record.write(tmp_path / "eval.json")
        raw, again = json.loads(path.read_text()), json.loads((tmp_path / "eval.json").read_text())
        assert {key: again[key] for key in raw} == raw, path  # nothing lost or changed; env_overrides {} added


def test_a_malformed_record_is_an_error_naming_the_file_and_the_field(tmp_path: Path) -> None:
    (tmp_path / "eval.json").write_text('{"task": "pendulum"}')
    (tmp_path / "run.json").write_text('{"task": "pendulum", "reward": "semantic", "seed": "zero"}')
    with pytest.raises(RecordError, match=r"eval\.json is not a valid eval\.json: run: Field required"):
        EvalRecord.read(tmp_path / "eval.json")
    with pytest.raises(RecordError, match=r"run\.json is not a valid run\.json: seed: "):
        RunRecord.read(tmp_path)
