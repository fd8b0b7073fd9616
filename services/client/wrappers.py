"""Gymnasium wrappers that train on a reward spec served by the embedder, from any project.

    env = SemanticReward(gym.make("Pendulum-v1"), "configs/pendulum.yaml")   # or a dict, a RewardSpec, a spec id
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    info["physical_reward"], info["description"]                              # the env's own reward, the sentence

The reward is the spec's (`POST /v1/specs/{id}/rewards`: the service describes the state and scores it); the env's
own reward moves to `info["physical_reward"]`. `SemanticRewardVector` does the same for a `gymnasium.vector` env
with one request per vector step.

The optional cache (`cache=True`, the default) keeps each sentence's reward: the wrapper describes a state locally
with the same template code the service runs (`linguafluid.spec`) and asks the service only for sentences it has
not scored yet. It is exact: a sentence's reward is fixed once the service has scored it, and the wrapper checks
each sentence it is sent back against its own, turning the cache off (with a warning) if they ever differ.
"""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv, VectorWrapper
from linguafluid.client.reward_client import RewardClient
from linguafluid.spec.scorer import SpecLike, SpecScorer, numeric_info, reached_state

__all__ = ["SemanticReward", "SemanticRewardVector", "SpecScorer", "numeric_info"]


class _ScoredBySpec:
    """What both wrappers hold: a client (their own, or the one given) and the scorer of their spec."""

    client: RewardClient
    scorer: SpecScorer

    def _connect(
        self, spec: SpecLike, url: str | None, api_key: str | None, client: RewardClient | None, cache: bool
    ) -> None:
        self.client = client or RewardClient(url, api_key=api_key)
        self.scorer = SpecScorer(spec, self.client, cache=cache)

    @property
    def spec_id(self) -> str:
        """The id of the spec whose rewards this env returns (registered on construction where given by content)."""
        return self.scorer.spec_id


class SemanticReward(_ScoredBySpec, gym.Wrapper):
    """Replaces an env's reward with a reward spec's, served by the embedder at `url`.

    `spec`: a dict (a spec, or a config's reward part), the path of a config YAML, a `RewardSpec`, or the id of a
    registered spec. `url` and `api_key` default to $LF_EMBEDDER_URL and $LF_EMBEDDER_API_KEY.
    """

    def __init__(
        self,
        env: gym.Env,
        spec: SpecLike,
        url: str | None = None,
        api_key: str | None = None,
        *,
        client: RewardClient | None = None,
        cache: bool = True,
    ) -> None:
        super().__init__(env)
        self._connect(spec, url, api_key, client, cache)

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        obs, physical, terminated, truncated, info = self.env.step(action)
        rewards, sentences = self.scorer.score([np.asarray(obs)], [info], actions=[action])
        info = {**info, "physical_reward": float(physical), "description": sentences[0]}
        return obs, float(rewards[0]), terminated, truncated, info

    def close(self) -> None:
        super().close()
        self.client.close()


class SemanticRewardVector(_ScoredBySpec, VectorWrapper):
    """`SemanticReward` for a `gymnasium.vector` env: each vector step's states go in one request.

    `infos["physical_reward"]` holds the env's own rewards and `infos["description"]` the sentences. Under the
    next-step autoreset (Gymnasium's default) the step that resets a finished env is no transition: its reward
    stays the env's own 0 and it is not scored. Under same-step autoreset the final observation is scored.
    """

    def __init__(
        self,
        env: VectorEnv,
        spec: SpecLike,
        url: str | None = None,
        api_key: str | None = None,
        *,
        client: RewardClient | None = None,
        cache: bool = True,
    ) -> None:
        super().__init__(env)
        self._connect(spec, url, api_key, client, cache)
        self.autoreset_mode = env.metadata.get("autoreset_mode", AutoresetMode.NEXT_STEP)
        self._resetting = np.zeros(self.num_envs, dtype=bool)

    def reset(self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None) -> Any:
        self._resetting[:] = False
        # (a seed per env, as Gymnasium's vector envs take them; its annotation says one int)
        return self.env.reset(seed=seed, options=options)  # type: ignore[arg-type]

    def step(self, actions: Any) -> Any:
        observations, physical, terminated, truncated, infos = self.env.step(actions)
        physical = np.asarray(physical, dtype=np.float64)
        rewards = physical.copy() if self.autoreset_mode == AutoresetMode.NEXT_STEP else np.zeros(self.num_envs)
        scored = [i for i in range(self.num_envs) if not self._resetting[i]]
        if self.autoreset_mode != AutoresetMode.NEXT_STEP:
            scored = list(range(self.num_envs))
        states = [self._final_observation(observations, infos, i, terminated, truncated) for i in scored]
        env_infos = [_env_info(infos, i) for i in scored]
        descriptions = [""] * self.num_envs
        if scored:
            values, sentences = self.scorer.score(states, env_infos, actions=[actions[i] for i in scored])
            rewards[scored] = values
            for i, sentence in zip(scored, sentences, strict=True):
                descriptions[i] = sentence
        self._resetting = np.logical_or(terminated, truncated)
        infos = {**infos, "physical_reward": physical, "description": np.array(descriptions, dtype=object)}
        return observations, rewards, terminated, truncated, infos

    def _final_observation(self, observations: Any, infos: dict, i: int, terminated: Any, truncated: Any) -> Any:
        same_step = self.autoreset_mode == AutoresetMode.SAME_STEP and "final_obs" in infos
        return reached_state(
            observations[i], bool(terminated[i] or truncated[i]), infos["final_obs"][i] if same_step else None
        )

    def close(self, **kwargs: Any) -> None:
        super().close(**kwargs)
        self.client.close()


def _env_info(infos: dict[str, Any], i: int) -> dict[str, Any]:
    """Env i's entries of a vector env's info dict: the arrays whose `_key` mask (where there is one) marks env i."""
    entries = {}
    for key, value in infos.items():
        if key.startswith("_") or key in ("final_info", "final_obs") or not isinstance(value, np.ndarray):
            continue
        mask = infos.get(f"_{key}")
        if mask is None or mask[i]:
            entries[key] = value[i]
    return entries
