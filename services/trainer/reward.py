"""Rewards for training: the SB3 VecEnv wrapper that swaps rewards, and the rollout buffer that takes them late.

The physical reward is the env's own (no wrapper); the semantic one describes each env's new state with the task's
template (`linguafluid.spec`) and asks the embedder, through `linguafluid.client.RewardClient`, for a chunk of
steps' rewards in one `/reward` call with the config's transform.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

import numpy as np
from linguafluid.client import RewardClient
from linguafluid.settings import TrainerSettings
from linguafluid.spec import StateTemplate, TransformSpec
from linguafluid.trainer.config import EmbedderClientConfig
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

SAMPLES_KEPT = 8  # sentences of a rollout kept for the dashboard


def client_from_config(config: EmbedderClientConfig, url: str | None = None) -> RewardClient:
    """URL: the argument, else $LF_EMBEDDER_URL, else the config's; API key from $LF_EMBEDDER_API_KEY."""
    settings = TrainerSettings()
    return RewardClient(
        url or settings.embedder_url or config.url,
        model=config.model,
        api_key=settings.embedder_api_key,
        timeout_s=config.timeout_s,
        retry_for_s=config.retry_for_s,
    )


def describe_batch(
    template: StateTemplate, observations: np.ndarray, dones: np.ndarray, infos: Sequence[dict[str, Any]]
) -> list[str]:
    """One sentence per env about the state each step reached (the terminal one where an episode just ended)."""
    states = [
        info["terminal_observation"] if dones[i] and "terminal_observation" in info else observations[i]
        for i, info in enumerate(infos)
    ]
    return template.describe_many(np.asarray(states), infos)


class SemanticRewardVecEnv(VecEnvWrapper):
    """Replaces the env's reward by cos(phi(goal), phi(description of the new state)), or a transform of it
    (one `/reward` request per chunk, whatever the transform).

    The physical reward stays in `info["physical_reward"]`, the state's sentence in `info["description"]`, the
    semantic reward in `info["semantic_reward"]`. With `deferred=True` a step returns a placeholder 0 (and
    `info["semantic_reward"]` is None: it is not known yet) and its descriptions join a queue that a background
    thread sends to the embedder in chunks of `chunk` descriptions; `DeferredRewardBuffer` adds the real rewards
    when the rollout ends. PPO needs rewards only then, so embedding overlaps simulation and the policy's forward
    passes, and the embedder sees large batches instead of one sentence per call.
    """

    def __init__(
        self,
        venv: VecEnv,
        template: StateTemplate,
        goal: str,
        client: RewardClient,
        *,
        deferred: bool,
        chunk: int = 256,
        transform: TransformSpec | None = None,
    ) -> None:
        super().__init__(venv)
        self.template = template
        self.goal = goal
        self.client = client
        self.transform = transform or TransformSpec()
        self.deferred = deferred
        self.chunk = max(chunk, self.num_envs)
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="reward") if deferred else None
        self._queued: list[str] = []
        self._pending: list[Future[np.ndarray]] = []
        self._steps = 0
        # env 0's latest steps as (sentence, physical reward) until their semantic rewards are known, then in
        # `samples` as (sentence, semantic reward, physical reward): what the dashboard shows of a rollout
        self._recent: deque[tuple[str, float]] = deque(maxlen=SAMPLES_KEPT)
        self._samples: deque[tuple[str, float, float]] = deque(maxlen=SAMPLES_KEPT)

    def reset(self) -> Any:
        return self.venv.reset()

    def step_wait(self) -> Any:
        observations, physical, dones, infos = self.venv.step_wait()
        descriptions = describe_batch(self.template, observations, dones, infos)
        for info, reward, description in zip(infos, physical, descriptions, strict=True):
            info["physical_reward"] = float(reward)
            info["description"] = description
            info["semantic_reward"] = None
        if self._pool is not None:
            self._recent.append((descriptions[0], float(physical[0])))
            self._queued.extend(descriptions)
            self._steps += 1
            if len(self._queued) >= self.chunk:
                self._submit()
            return observations, np.zeros_like(physical), dones, infos
        semantic = self._score(descriptions)
        for info, reward in zip(infos, semantic, strict=True):
            info["semantic_reward"] = float(reward)
        self._samples.append((descriptions[0], float(semantic[0]), float(physical[0])))
        return observations, semantic.astype(physical.dtype), dones, infos

    def _submit(self) -> None:
        assert self._pool is not None
        queued, self._queued = self._queued, []
        self._pending.append(self._pool.submit(self._score, queued))

    def _score(self, descriptions: list[str]) -> np.ndarray:
        return self.client.rewards(self.goal, descriptions, transform=self.transform)

    def drain(self) -> np.ndarray:
        """(steps, n_envs) semantic rewards of every step since the last drain, in order (waits for them)."""
        if self._queued:
            self._submit()
        pending, self._pending = self._pending, []
        steps, self._steps = self._steps, 0
        if not pending:
            return np.zeros((0, self.num_envs))
        rewards = np.concatenate([future.result() for future in pending]).reshape(steps, self.num_envs)
        self._keep_samples(rewards)
        return rewards

    @property
    def samples(self) -> list[tuple[str, float, float]]:
        """(sentence, semantic reward, physical reward) of env 0's latest steps whose rewards are known."""
        return list(self._samples)

    def _keep_samples(self, rewards: np.ndarray) -> None:
        """Pair the sentences kept since the last drain with their rewards ((steps, n_envs), oldest first)."""
        recent, self._recent = list(self._recent), deque(maxlen=SAMPLES_KEPT)
        latest = rewards[len(rewards) - len(recent) :, 0]
        self._samples.extend((s, float(r), p) for (s, p), r in zip(recent, latest, strict=True))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
        self.client.close()
        self.venv.close()


class DeferredRewardBuffer(RolloutBuffer):
    """A RolloutBuffer that adds the deferred semantic rewards of its `reward_source` before computing returns.

    SB3 stores the step's reward (our placeholder 0) plus, on time-limit truncation, gamma * V(terminal obs);
    adding the semantic reward afterwards gives exactly what a synchronous reward would have stored. SB3 builds the
    buffer itself: pass `rollout_buffer_class=DeferredRewardBuffer, rollout_buffer_kwargs={"reward_source": env}`.
    """

    def __init__(self, *args: Any, reward_source: SemanticRewardVecEnv, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.reward_source = reward_source
        self.semantic_rewards: np.ndarray | None = None  # (n_steps, n_envs) of the latest rollout

    def compute_returns_and_advantage(self, last_values: Any, dones: np.ndarray) -> None:
        semantic = self.reward_source.drain()
        if semantic.shape != self.rewards.shape:
            raise RuntimeError(f"{semantic.shape} deferred rewards for a buffer of {self.rewards.shape}")
        self.rewards += semantic.astype(self.rewards.dtype)
        self.semantic_rewards = semantic
        super().compute_returns_and_advantage(last_values, dones)


def deferred_reward_kwargs(wrapper: SemanticRewardVecEnv) -> dict[str, Any]:
    """PPO keyword arguments that make its rollout buffer add `wrapper`'s deferred rewards."""
    return {"rollout_buffer_class": DeferredRewardBuffer, "rollout_buffer_kwargs": {"reward_source": wrapper}}
