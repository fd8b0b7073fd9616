"""`train`: PPO on the semantic or the physical reward, into a run folder.

runs/<task>__<reward>__<seed>__<stamp>/
    config.yaml      the task config as used        run.json     what was run, and how long it took
    model.zip        the final policy               checkpoints/ periodic checkpoints (for --resume)
    vecnormalize.pkl VecNormalize's statistics, where the config normalizes (ppo.normalize)
    progress.csv     one row a rollout (run_log.py)  events.*     TensorBoard logs
"""

from __future__ import annotations

import logging
from dataclasses import replace
from datetime import UTC, datetime
from pathlib import Path

import torch
import yaml
from linguafluid.trainer.checkpoints import RecordedCheckpoints, SessionRecorder, latest_checkpoint
from linguafluid.trainer.config import ConfigError, TaskConfig, load_config
from linguafluid.trainer.envs import make_vec_env
from linguafluid.trainer.normalization import STATISTICS_FILE, normalized_env, save_statistics
from linguafluid.trainer.options import TrainOptions
from linguafluid.trainer.overlap import collect_rollouts_overlapped
from linguafluid.trainer.progress import ProgressPublisher
from linguafluid.trainer.records import RunRecord
from linguafluid.trainer.reward import SemanticRewardVecEnv, deferred_reward_kwargs, scorer_from_config
from linguafluid.trainer.rollout_logger import RolloutLogger
from linguafluid.trainer.run_log import run_logger
from stable_baselines3 import PPO
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.vec_env import VecEnv

log = logging.getLogger("linguafluid.trainer")
REWARDS = ("semantic", "physical")


def run_label(config: TaskConfig) -> str:
    """The label a semantic run carries in the results table: its config's `label` (every shipped config has one:
    "default", "paper's template", a candidate's name; `propose` writes "proposal #N"), else "custom"."""
    from linguafluid.trainer.compare import UNLABELLED

    return config.label or UNLABELLED


def run_name(config: TaskConfig, reward: str, seed: int) -> str:
    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
    return f"{config.task}__{reward}__{seed}__{stamp}"


def new_run_dir(runs_dir: Path, name: str) -> Path:
    """Create and return a fresh run folder; runs started in the same second get -2, -3, ... suffixes."""
    runs_dir.mkdir(parents=True, exist_ok=True)
    for attempt in range(1, 1000):
        run_dir = runs_dir / (name if attempt == 1 else f"{name}-{attempt}")
        try:
            run_dir.mkdir()  # atomic: two trainers never share a folder
            return run_dir
        except FileExistsError:
            continue
    raise FileExistsError(f"no free run folder for {name} in {runs_dir}")


def build_env(config: TaskConfig, options: TrainOptions, run_dir: Path) -> tuple[VecEnv, SemanticRewardVecEnv | None]:
    """The run's envs: its semantic reward around them (for a semantic run), RL-Zoo's VecNormalize outside."""
    venv = make_vec_env(
        config,
        local=options.local,
        n_envs=options.n_envs,
        connect=options.connect,
        min_workers=options.min_workers,
        stack_workers=options.workers_of(config.task),
    )
    wrapper = None
    if options.reward == "semantic":
        try:  # the config's spec, registered before the first step
            scorer = scorer_from_config(config.reward_spec(), config.embedder, url=options.embedder_url)
        except BaseException:
            venv.close()
            raise
        venv = wrapper = SemanticRewardVecEnv(venv, scorer, deferred=True)
    if config.ppo.normalize:
        statistics = run_dir / STATISTICS_FILE if options.resume is not None else None
        venv = normalized_env(venv, gamma=config.ppo.gamma, rewards=options.reward == "physical", statistics=statistics)
    return venv, wrapper


def train(options: TrainOptions) -> Path:
    """Train and save; returns the run folder."""
    if options.reward not in REWARDS:
        raise ValueError(f"reward must be one of {REWARDS}, not {options.reward!r}")
    if options.threads is not None and options.threads < 1:
        raise ConfigError(f"--threads must be at least 1, not {options.threads}")
    if options.resume is not None:
        run_dir = options.resume
        config = load_config(run_dir / "config.yaml")
        record = RunRecord.read(run_dir)
        local = record.local if record.local is not None else options.local  # the same kind of envs
        options = replace(options, reward=record.reward, seed=record.seed, local=local)  # the caller's stays as it was
    else:
        if options.config is not None:
            config = options.config
        elif options.config_path is not None:
            config = load_config(options.config_path)
        else:
            raise ConfigError("train needs a config (--config FILE, or --env-id ID --spec SPEC)")
        if options.reward == "semantic":
            config.reward_spec()  # a ConfigError before any folder is made where the config has none
        run_dir = new_run_dir(options.runs_dir, run_name(config, options.reward, options.seed))
        (run_dir / "config.yaml").write_text(yaml.safe_dump(config.model_dump(), sort_keys=False))
        record = RunRecord(
            task=config.task,
            reward=options.reward,
            seed=options.seed,
            local=options.local,
            spec_id=config.reward_spec().id if options.reward == "semantic" else None,
            reward_label=run_label(config) if options.reward == "semantic" else None,
        )
        record.write(run_dir)
    total = options.timesteps or config.timesteps
    if options.threads is not None:
        # two runs on two cores with torch's default (every core each) trained MountainCar's 8-step rollouts at
        # 24 env-steps/s against 600 with one thread each
        torch.set_num_threads(options.threads)
    env, wrapper = build_env(config, options, run_dir)
    publisher = ProgressPublisher.open(run_dir.name, connect=options.connect, local=options.local)
    run_labels = {"run": run_dir.name, "task": config.task, "reward": options.reward}
    ppo_kwargs = config.ppo.sb3_kwargs()
    logger = None
    try:
        model = _load_or_create(run_dir, env, wrapper, options, ppo_kwargs)
        model.overlap_steps = options.overlap_steps
        logger = run_logger(run_dir, resumed_at=model.num_timesteps if options.resume is not None else None)
        model.set_logger(logger)
        remaining = total - model.num_timesteps
        session = SessionRecorder(run_dir, record, wrapper, options.local, model.num_timesteps)
        checkpoints = RecordedCheckpoints(max(options.checkpoint_every // env.num_envs, 1), run_dir, session)
        if remaining > 0:
            model.learn(
                remaining,
                callback=CallbackList([checkpoints, RolloutLogger(wrapper, total, publisher, run_labels)]),
                reset_num_timesteps=False,
                progress_bar=options.progress_bar,
            )
        model.save(run_dir / "model.zip")
        save_statistics(env, run_dir)
    finally:
        env.close()
        if logger is not None:  # progress.csv and the TensorBoard events, closed (no ResourceWarning)
            logger.close()
        if publisher is not None:
            publisher.close()
    wall = session.write(model.num_timesteps, ended=True)
    log.info("run saved in %s (%d timesteps, %.0f s)", run_dir, model.num_timesteps, wall)
    return run_dir


class TrainingPPO(PPO):
    """PPO whose saved files leave out the rollout buffer's class and arguments: they hold the live reward
    source (threads, an HTTP client), and a saved policy is evaluated without any buffer. Its rollout sends each
    step before the last one's bookkeeping (`linguafluid.trainer.overlap`) unless `overlap_steps` is false."""

    overlap_steps = True

    def collect_rollouts(
        self, env: VecEnv, callback: BaseCallback, rollout_buffer: RolloutBuffer, n_rollout_steps: int
    ) -> bool:
        if not self.overlap_steps:
            return super().collect_rollouts(env, callback, rollout_buffer, n_rollout_steps)
        return collect_rollouts_overlapped(self, env, callback, rollout_buffer, n_rollout_steps)

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "rollout_buffer_class", "rollout_buffer_kwargs", "overlap_steps"]


def _load_or_create(
    run_dir: Path, env: VecEnv, wrapper: SemanticRewardVecEnv | None, options: TrainOptions, ppo_kwargs: dict
) -> TrainingPPO:
    buffer = deferred_reward_kwargs(wrapper) if wrapper is not None else {}
    if options.resume is not None:
        checkpoint = latest_checkpoint(run_dir)
        model = TrainingPPO.load(checkpoint, env=env, device="cpu", **buffer)
        log.info("resuming %s from %s at %d timesteps", run_dir, checkpoint.name, model.num_timesteps)
        return model
    return TrainingPPO("MlpPolicy", env, seed=options.seed, device="cpu", verbose=0, **buffer, **ppo_kwargs)
