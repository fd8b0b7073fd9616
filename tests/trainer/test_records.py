"""eval.json and report.json are strict JSON: undefined numbers are null, never NaN."""

from __future__ import annotations

import json
import math
from pathlib import Path

from linguafluid.trainer.records import write_json


def test_non_finite_numbers_become_null_at_any_depth(tmp_path: Path) -> None:
    record = {"tau": math.nan, "taus": [0.5, math.nan], "nested": {"inf": -math.inf, "pair": (1.0, math.nan)}, "n": 3}
    write_json(tmp_path / "r.json", record)
    text = (tmp_path / "r.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    loaded = json.loads(text, parse_constant=lambda name: (_ for _ in ()).throw(ValueError(name)))
    assert loaded == {"tau": None, "taus": [0.5, None], "nested": {"inf": None, "pair": [1.0, None]}, "n": 3}
