"""The progress a training run reports once a rollout: a log line (steps, steps/s, return, ETA), the semantic
reward's and the sentence cache's figures in the run's logs, and the dashboard's curves (a TrainerProgress)."""

from __future__ import annotations

import logging
import time

from linguafluid.trainer.progress import ProgressPublisher, progress_message
from linguafluid.trainer.reward import DeferredRewardBuffer, SemanticRewardVecEnv
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

log = logging.getLogger("linguafluid.trainer")


class RolloutLogger(BaseCallback):
    """Records, each rollout, the mean semantic reward per step and the sentence cache's hit rate, and logs a progress
    line (steps, steps/s, return, ETA): what a person watching `make run` sees while the progress bar is off. With
    a `publisher`, the same figures go out as a TrainerProgress (the dashboard's curves)."""

    def __init__(
        self,
        wrapper: SemanticRewardVecEnv | None,
        total: int,
        publisher: ProgressPublisher | None = None,
        run: dict[str, str] | None = None,
    ) -> None:
        super().__init__()
        self.wrapper = wrapper
        self.total = total
        self.publisher = publisher
        self.run = run or {}
        self._started = time.perf_counter()
        self._first_step: int | None = None

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        model = self.model
        assert isinstance(model, PPO)  # (the trainer's algorithm: the one with a rollout buffer of n_steps)
        buffer = model.rollout_buffer
        semantic = buffer.semantic_rewards if isinstance(buffer, DeferredRewardBuffer) else None
        parts = []
        hit_rate = self.wrapper.scorer.cache_hit_rate if self.wrapper is not None else None
        if semantic is not None:
            self.logger.record("rollout/semantic_reward_mean", float(semantic.mean()))
        if hit_rate is not None:
            self.logger.record("embedder/cache_hit_rate", hit_rate)
            parts.append(f"cache hits {hit_rate:.0%}")
        steps = self.model.num_timesteps
        if self._first_step is None:
            self._first_step = steps - model.n_steps * self.training_env.num_envs
        rate = (steps - self._first_step) / max(time.perf_counter() - self._started, 1e-9)
        returns = [info["r"] for info in self.model.ep_info_buffer] if self.model.ep_info_buffer else []
        if returns:
            parts.insert(0, f"return {sum(returns) / len(returns):.1f} (last {len(returns)} episodes)")
        if semantic is not None:
            parts.insert(1, f"semantic reward {float(semantic.mean()):.3f}/step")
        if self.publisher is not None:
            self.publisher.publish(
                progress_message(
                    run=self.run.get("run", ""),
                    task=self.run.get("task", ""),
                    reward=self.run.get("reward", ""),
                    steps=steps,
                    total_steps=self.total,
                    steps_per_second=rate,
                    returns=returns,
                    semantic_reward=None if semantic is None else float(semantic.mean()),
                    # SB3 records the update's figures after this callback, and dumps them at the next rollout
                    explained_variance=self.logger.name_to_value.get("train/explained_variance"),
                    cache_hit_rate=hit_rate,
                    samples=self.wrapper.samples if self.wrapper is not None else (),
                )
            )
        # PPO collects whole rollouts, so the last one can end past the total: nothing is left then, not "-0 min"
        eta = max(self.total - steps, 0) / rate if rate > 0 else float("inf")
        log.info(
            "step %d/%d (%.0f%%), %.0f steps/s, %s, ETA %s",
            steps,
            self.total,
            100 * steps / self.total,
            rate,
            ", ".join(parts) or "no episode finished yet",
            f"{eta / 60:.0f} min" if eta != float("inf") else "?",
        )
