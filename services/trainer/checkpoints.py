"""A run's checkpoints (checkpoints/rl_model_<steps>_steps.zip, what `train --resume` goes on from) and run.json's
record of each training session, written at every checkpoint and at the end, so a session cut off resumes from
its last checkpoint with the record saying how far it got."""

from __future__ import annotations

import time
from pathlib import Path

from linguafluid.trainer.normalization import save_statistics
from linguafluid.trainer.records import RunRecord
from linguafluid.trainer.reward import SemanticRewardVecEnv
from stable_baselines3.common.callbacks import CheckpointCallback


def checkpoint_steps(checkpoint: Path) -> int:
    """The training steps a checkpoint was saved at, read off its name (rl_model_<steps>_steps.zip)."""
    return int(checkpoint.stem.split("_")[-2])


def run_checkpoints(run_dir: Path) -> list[Path]:
    """A run's checkpoints, oldest first (by step count)."""
    return sorted((run_dir / "checkpoints").glob("rl_model_*_steps.zip"), key=checkpoint_steps)


def latest_checkpoint(run_dir: Path) -> Path:
    """The newest checkpoint of a run (by step count), else its final model."""
    checkpoints = run_checkpoints(run_dir)
    if checkpoints:
        return checkpoints[-1]
    if (run_dir / "model.zip").exists():
        return run_dir / "model.zip"
    raise FileNotFoundError(f"{run_dir} has no checkpoint to resume from")


class SessionRecorder:
    """run.json for one training session: the record the session started from, plus the session so far."""

    def __init__(
        self,
        run_dir: Path,
        record: RunRecord,
        wrapper: SemanticRewardVecEnv | None,
        local: bool,
        from_timesteps: int,
    ) -> None:
        self.run_dir = run_dir
        self.local = local
        self.scorer = wrapper.scorer if wrapper else None
        # the session starts where its checkpoint stands, whatever a later, lost checkpoint's record said
        self.at_start = record.model_copy(update={"timesteps": from_timesteps})
        self.started = time.perf_counter()

    def write(self, timesteps: int, ended: bool) -> float:
        """Write the record at `timesteps`; returns the session's wall time so far."""
        wall = time.perf_counter() - self.started
        hit_rate = self.scorer.cache_hit_rate if self.scorer else None
        record = self.at_start.after_session(timesteps, wall, hit_rate, self.local, ended=ended)
        record.write(self.run_dir)
        if not ended:  # the record at the session's end names its last checkpoint, not the one it started from
            self.at_start = self.at_start.model_copy(update={"checkpointed": record.checkpointed})
        return wall


class RecordedCheckpoints(CheckpointCallback):
    """Checkpoints in the run's checkpoints/ folder, each followed by run.json's record up to it: a session cut off
    later resumes from that checkpoint with the record saying how far it got."""

    def __init__(self, save_freq: int, run_dir: Path, session: SessionRecorder) -> None:
        super().__init__(save_freq=save_freq, save_path=str(run_dir / "checkpoints"))
        self.session = session

    def _on_step(self) -> bool:
        if self.n_calls % self.save_freq == 0:
            super()._on_step()
            save_statistics(self.training_env, self.session.run_dir)  # the statistics the checkpoint goes on with
            self.session.write(self.num_timesteps, ended=False)
        return True
