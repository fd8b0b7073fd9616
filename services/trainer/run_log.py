"""A run's SB3 logger: progress.csv (one row a rollout) and TensorBoard events, in the run folder.

SB3's own csv writer starts its file empty, so a resumed run would lose every row before the resume. Here a resumed
run keeps the rows up to the step it resumes from; rows after it were written for steps that are now done again,
so they go.
"""

from __future__ import annotations

import csv
from pathlib import Path

from stable_baselines3.common.logger import CSVOutputFormat, Logger, configure

STEP_COLUMN = "time/total_timesteps"


class ContinuedCSVOutputFormat(CSVOutputFormat):
    """SB3's csv writer, starting from the rows of `path` up to step `kept_until` (all of SB3's writing after that,
    new columns included, is its own)."""

    def __init__(self, path: Path, kept_until: int) -> None:
        header, rows = _rows_until(path, kept_until)
        super().__init__(str(path))  # opens the file anew, empty
        if header:
            self.keys = list(header)
            csv.writer(self.file, lineterminator="\n").writerows([header, *rows])
            self.file.flush()


def run_logger(run_dir: Path, resumed_at: int | None = None) -> Logger:
    """The run's logger; `resumed_at`: the step a resumed run goes on from (its earlier rows are kept)."""
    if resumed_at is None:
        return configure(str(run_dir), ["csv", "tensorboard"])
    logger = configure(str(run_dir), ["tensorboard"])
    logger.output_formats.append(ContinuedCSVOutputFormat(run_dir / "progress.csv", resumed_at))
    return logger


def _rows_until(path: Path, step: int) -> tuple[list[str], list[list[str]]]:
    if not path.exists():
        return [], []
    with path.open(newline="") as file:
        reader = csv.reader(file)
        header = next(reader, [])
        if STEP_COLUMN not in header:
            return [], []
        column = header.index(STEP_COLUMN)
        return header, [row for row in reader if row[column] and float(row[column]) <= step]
