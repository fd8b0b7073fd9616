"""The records a run folder holds, written and read here only: run.json (`RunRecord`), and strict JSON for the
others (eval.json, report.json), where a NaN or infinity (a constant-reward rollout's undefined rank correlation,
say) is written as null, so every file parses with any JSON reader."""

from __future__ import annotations

import json
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from linguafluid.figures import finite_or_null
from pydantic import BaseModel, ConfigDict

RUN_RECORD = "run.json"


class RunRecord(BaseModel):
    """run.json: what was run, and, once a training session ends, how far and how fast. A resumed run adds its
    sessions' wall time. Fields older folders lack read as None; fields they have that this lacks are ignored."""

    model_config = ConfigDict(extra="ignore")

    task: str
    reward: str
    seed: int
    timesteps: int = 0
    local: bool | None = None  # None: a folder from before the field; resume then keeps the command line's choice
    wall_time_s: float = 0.0
    env_steps_per_s: float | None = None
    embedder_cache_hit_rate: float | None = None
    finished: str | None = None  # ISO time the last session ended

    @classmethod
    def read(cls, run_dir: Path) -> RunRecord:
        return cls.model_validate_json((run_dir / RUN_RECORD).read_bytes())

    @classmethod
    def read_if_any(cls, run_dir: Path) -> RunRecord | None:
        return cls.read(run_dir) if (run_dir / RUN_RECORD).exists() else None

    def write(self, run_dir: Path) -> None:
        write_json(run_dir / RUN_RECORD, self.model_dump(exclude_none=True))

    def after_session(
        self, timesteps: int, wall_s: float, cache_hit_rate: float | None, local: bool | None
    ) -> RunRecord:
        """This record with one more training session counted: `timesteps` reached in `wall_s` seconds."""
        return self.model_copy(
            update={
                "timesteps": timesteps,
                "wall_time_s": self.wall_time_s + wall_s,
                "env_steps_per_s": (timesteps - self.timesteps) / wall_s if wall_s > 0 else None,
                "local": local,
                "embedder_cache_hit_rate": cache_hit_rate,
                "finished": datetime.now(UTC).isoformat(timespec="seconds"),
            }
        )


def write_json(path: Path, record: Any) -> None:
    path.write_text(json.dumps(finite_or_null(record), indent=2, allow_nan=False))
