"""Strict JSON records (eval.json, report.json): a NaN or infinity (a constant-reward rollout's undefined rank
correlation, say) is written as null, so every file parses with any JSON reader."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any


def finite_or_null(value: Any) -> Any:
    """The value with every non-finite float, at any depth of dicts, lists and tuples, replaced by None."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {key: finite_or_null(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [finite_or_null(item) for item in value]
    return value


def write_json(path: Path, record: Any) -> None:
    path.write_text(json.dumps(finite_or_null(record), indent=2, allow_nan=False))
