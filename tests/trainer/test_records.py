"""The run folder's records: run.json as a `RunRecord`; eval.json and report.json as strict JSON (NaN is null)."""

from __future__ import annotations

import json
import math
from pathlib import Path

from linguafluid.trainer.records import RunRecord, write_json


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
