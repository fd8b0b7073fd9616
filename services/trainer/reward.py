"""Rewards for training: the SB3 VecEnv wrapper that swaps rewards, and the rollout buffer that takes them late.

The physical reward is the env's own (no wrapper); the semantic one is the config's reward spec, scored by
`linguafluid.spec.scorer.SpecScorer` (registered once at the start, states described here, the spec route for the
sentences its exact cache does not hold): the one reward path evaluation, the prompt lab and the client's wrappers
use too. This wrapper only adapts it to SB3 and defers it to the end of a rollout.
"""

from __future__ import annotations

from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

import numpy as np
from linguafluid.client import RewardClient
from linguafluid.spec.scorer import SpecLike, SpecScorer, numeric_info, reached_state
from linguafluid.trainer.config import EmbedderClientConfig
from linguafluid.trainer.options import TrainOptions
from linguafluid.trainer.vecenvs.unit_actions import env_actions
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

SAMPLES_KEPT = 8  # sentences of a rollout kept for the dashboard


def client_from_config(config: EmbedderClientConfig, url: str | None = None) -> RewardClient:
    """URL: the argument (a command's `--embedder`), else $LF_EMBEDDER_URL, else the config's; API key from
    $LF_EMBEDDER_API_KEY (or its _FILE): the trainer's options as the environment sets them."""
    environment = TrainOptions.from_environment()
    return RewardClient(
        url or environment.embedder_url or config.url,
        model=config.model,
        api_key=environment.embedder_api_key,
        timeout_s=config.timeout_s,
        retry_for_s=config.retry_for_s,
    )


def scorer_from_config(spec: SpecLike, config: EmbedderClientConfig, url: str | None = None) -> SpecScorer:
    """`spec` registered with the embedder the config (or `url`, or $LF_EMBEDDER_URL) names, and its scorer."""
    client = client_from_config(config, url)
    try:
        return SpecScorer(spec, client)
    except BaseException:
        client.close()
        raise


class SemanticRewardVecEnv(VecEnvWrapper):
    """Replaces the env's reward by its spec's (cos(phi(goal), phi(description of the new state)), or a transform
    of it), scored by `scorer`.

    The physical reward stays in `info["physical_reward"]`, the state's sentence in `info["description"]`, the
    semantic reward in `info["semantic_reward"]`. With `deferred=True` a step returns a placeholder 0 (and
    `info["semantic_reward"]` is None: it is not known yet) and its states join a queue that a background thread
    scores in chunks of `chunk` states; `DeferredRewardBuffer` adds the real rewards when the rollout ends. PPO
    needs rewards only then, so scoring overlaps simulation and the policy's forward passes, and the embedder sees
    large batches instead of one state per call. Closing the wrapper closes the scorer's client.
    """

    def __init__(self, venv: VecEnv, scorer: SpecScorer, *, deferred: bool, chunk: int = 256) -> None:
        super().__init__(venv)
        self.scorer = scorer
        self.deferred = deferred
        self.chunk = max(chunk, self.num_envs)
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="reward") if deferred else None
        self._queued: list[tuple[np.ndarray, dict[str, Any], str, np.ndarray | None]] = []
        self._actions: np.ndarray | None = None  # this step's, in the envs' units, where the template reads them
        self._pending: list[Future[tuple[np.ndarray, list[str]]]] = []
        self._steps = 0
        # env 0's latest steps as (sentence, physical reward) until their semantic rewards are known, then in
        # `samples` as (sentence, semantic reward, physical reward): what the dashboard shows of a rollout
        self._recent: deque[tuple[str, float]] = deque(maxlen=SAMPLES_KEPT)
        self._samples: deque[tuple[str, float, float]] = deque(maxlen=SAMPLES_KEPT)

    def reset(self) -> Any:
        return self.venv.reset()

    def step_async(self, actions: np.ndarray) -> None:
        if self.scorer.template.reads_action:
            self._actions = np.asarray(env_actions(self.venv, actions)).reshape(self.num_envs, -1)
        self.venv.step_async(actions)

    def step_wait(self) -> Any:
        observations, physical, dones, infos = self.venv.step_wait()
        assert isinstance(observations, np.ndarray)  # (a Box's: the template reads each row)
        states = [
            reached_state(observations[i], bool(dones[i]), info.get("terminal_observation"))
            for i, info in enumerate(infos)
        ]
        actions = self._actions if self.scorer.template.reads_action else None
        descriptions = self.scorer.describe(states, infos, actions)
        # what the service reads of each info, taken now: the infos gain this wrapper's keys below
        sent = [numeric_info(info) for info in infos] if self.scorer.template.reads_info else [{} for _ in infos]
        for info, reward, description in zip(infos, physical, descriptions, strict=True):
            info["physical_reward"] = float(reward)
            info["description"] = description
            info["semantic_reward"] = None
        if self._pool is not None:
            self._recent.append((descriptions[0], float(physical[0])))
            per_env = list(actions) if actions is not None else [None] * len(states)
            self._queued.extend(zip(states, sent, descriptions, per_env, strict=True))
            self._steps += 1
            if len(self._queued) >= self.chunk:
                self._submit()
            return observations, np.zeros_like(physical), dones, infos
        semantic, _ = self.scorer.score(states, sent, descriptions, actions)
        for info, reward in zip(infos, semantic, strict=True):
            info["semantic_reward"] = float(reward)
        self._samples.append((descriptions[0], float(semantic[0]), float(physical[0])))
        return observations, semantic.astype(physical.dtype), dones, infos

    def _submit(self) -> None:
        assert self._pool is not None
        queued, self._queued = self._queued, []
        states, infos, descriptions, actions = (list(column) for column in zip(*queued, strict=True))
        read = actions if self.scorer.template.reads_action else None
        self._pending.append(self._pool.submit(self.scorer.score, states, infos, descriptions, read))

    def drain(self) -> np.ndarray:
        """(steps, n_envs) semantic rewards of every step since the last drain, in order (waits for them)."""
        if self._queued:
            self._submit()
        pending, self._pending = self._pending, []
        steps, self._steps = self._steps, 0
        if not pending:
            return np.zeros((0, self.num_envs))
        rewards = np.concatenate([future.result()[0] for future in pending]).reshape(steps, self.num_envs)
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
        self.scorer.service.close()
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
