"""Strict JSON records (eval.json, report.json): a NaN or infinity (a constant-reward rollout's undefined rank
correlation, say) is written as null, so every file parses with any JSON reader."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from linguafluid.figures import finite_or_null


def write_json(path: Path, record: Any) -> None:
    path.write_text(json.dumps(finite_or_null(record), indent=2, allow_nan=False))
