"""The records a run folder holds, written and read here only: run.json (`RunRecord`), eval.json and its
eval-<override>.json siblings (`EvalRecord`), and strict JSON for all of them and for report.json: a NaN or
infinity (a constant-reward rollout's undefined rank correlation, say) is written as null, so every file parses
with any JSON reader."""

from __future__ import annotations

import json
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, TypeVar

from linguafluid.reporting import finite_or_null
from pydantic import BaseModel, ConfigDict, ValidationError

Record = TypeVar("Record", bound=BaseModel)

RUN_RECORD = "run.json"


class RecordError(ValueError):
    """A run folder's record is malformed or lacks a field: which file, and what is wrong first."""


def _validated(model: type[Record], path: Path) -> Record:
    try:
        return model.model_validate_json(path.read_bytes())
    except ValidationError as error:
        first = error.errors()[0]
        where = ".".join(str(part) for part in first["loc"]) or "the file"
        raise RecordError(f"{path} is not a valid {path.name}: {where}: {first['msg']}") from None


class EvalRecord(BaseModel):
    """eval.json: seeded rollouts of a run's policy. Correlations a rollout cannot define (a constant reward) are
    None; `rollouts_without_ranking` counts them."""

    model_config = ConfigDict(extra="ignore")

    run: str
    task: str
    reward: str
    seed: int
    timesteps: int
    episodes: int
    env_overrides: dict[str, Any] = {}  # e.g. {"xi0": 6.0}: the env made unlike training's
    physical_return_mean: float
    physical_return_std: float
    semantic_return_mean: float | None  # None: the run's config has no semantic reward
    # mean physical returns of the zero action (where the action box holds it) and of random actions, on the
    # policy's first seeds (`evaluate.BASELINE_EPISODES`); None in evaluations written before they were taken
    baselines: dict[str, float] | None = None
    kendall_tau_mean: float | None
    spearman_rho_mean: float | None
    kendall_tau_first_rollout: float | None
    spearman_rho_first_rollout: float | None
    rollouts_without_ranking: int
    returns: list[float]
    # per episode: whether it ended before its time limit (on success or on failure, as the env terminates)
    terminated: list[bool] = []
    kendall_tau: list[float | None]
    spearman_rho: list[float | None]

    @classmethod
    def read(cls, path: Path) -> EvalRecord:
        return _validated(cls, path)

    def write(self, path: Path) -> None:
        write_json(path, self.model_dump())


class RunRecord(BaseModel):
    """run.json: what was run, how far and how fast. Written when a run starts, at each checkpoint and when a
    training session ends, so a session cut off between checkpoints leaves the record of the checkpoint it resumes
    from. A resumed run adds its sessions' wall time. Fields older folders lack read as None; fields they have that
    this lacks are ignored."""

    model_config = ConfigDict(extra="ignore")

    task: str
    reward: str
    seed: int
    timesteps: int = 0
    local: bool | None = None  # None: a folder from before the field; resume then keeps the command line's choice
    wall_time_s: float = 0.0
    env_steps_per_s: float | None = None
    # the share of the session's states whose reward came from the scorer's sentence cache (runs trained before the
    # one reward path: the embedder's vector cache)
    embedder_cache_hit_rate: float | None = None
    finished: str | None = None  # ISO time the last session ended; None while one runs or after one was cut off
    checkpointed: str | None = None  # ISO time of the last checkpoint's record
    spec_id: str | None = None  # the semantic reward's spec id (RewardSpec.id), fixed when the run started
    # what the results table calls that reward ("default", "paper's template", a candidate's or proposal's name):
    # the run's own, so a config edited later relabels nothing
    reward_label: str | None = None

    @classmethod
    def read(cls, run_dir: Path) -> RunRecord:
        return _validated(cls, run_dir / RUN_RECORD)

    def write(self, run_dir: Path) -> None:
        write_json(run_dir / RUN_RECORD, self.model_dump(exclude_none=True))

    def after_session(
        self, timesteps: int, wall_s: float, cache_hit_rate: float | None, local: bool | None, ended: bool = True
    ) -> RunRecord:
        """This record (as the session started) with the session counted: `timesteps` reached in `wall_s` seconds.
        `ended` False: the session goes on, and this is its record at a checkpoint."""
        now = datetime.now(UTC).isoformat(timespec="seconds")
        return self.model_copy(
            update={
                "timesteps": timesteps,
                "wall_time_s": self.wall_time_s + wall_s,
                "env_steps_per_s": (timesteps - self.timesteps) / wall_s if wall_s > 0 else None,
                "local": local,
                "embedder_cache_hit_rate": cache_hit_rate,
                "finished": now if ended else None,
                "checkpointed": self.checkpointed if ended else now,
            }
        )


def write_json(path: Path, record: Any) -> None:
    path.write_text(json.dumps(finite_or_null(record), indent=2, allow_nan=False))
