"""Where a benchmark leaves its latest figures: a JSON record with the date, under bench/results/."""

from __future__ import annotations

import json
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np


def save_results(path: Path, **record: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    dated = {"date": datetime.now(UTC).isoformat(timespec="seconds"), **record}
    path.write_text(json.dumps(dated, indent=2))


def latency_ms(seconds: list[float]) -> dict[str, float]:
    """The p50 and p95 of round trips given in seconds, in milliseconds."""
    values = np.array(seconds) * 1000
    return {"p50_ms": float(np.percentile(values, 50)), "p95_ms": float(np.percentile(values, 95))}
