"""Where a benchmark leaves its latest figures: a JSON record with the date, under bench/results/."""

from __future__ import annotations

import json
from datetime import UTC, datetime
from pathlib import Path
from typing import Any


def save_results(path: Path, **record: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    dated = {"date": datetime.now(UTC).isoformat(timespec="seconds"), **record}
    path.write_text(json.dumps(dated, indent=2))
