"""The gymnasium wrappers against the real embedder (MiniLM): the spec's rewards replace the env's, the env's own
stay in the infos, a vector step is one request, and the sentence cache changes no reward."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
from linguafluid.client import RewardClient, SemanticReward, SemanticRewardVector

ROOT = Path(__file__).resolve().parents[2]
PENDULUM = ROOT / "configs" / "pendulum.yaml"


def rollout(env: gym.Env, steps: int, seed: int = 0) -> list[tuple]:
    env.reset(seed=seed)
    env.action_space.seed(seed)
    return [env.step(env.action_space.sample()) for _ in range(steps)]


def test_semantic_reward_gives_the_specs_rewards_and_keeps_the_physical_one(embedder_url: str) -> None:
    wrapped = SemanticReward(gym.make("Pendulum-v1"), PENDULUM, url=embedder_url)
    steps = rollout(wrapped, 60)
    plain = rollout(gym.make("Pendulum-v1"), 60)
    with RewardClient(embedder_url) as client:
        scored = client.score(wrapped.spec_id, [obs for obs, *_ in steps])
    np.testing.assert_array_equal([info["physical_reward"] for *_, info in steps], [r for _, r, *_ in plain])
    np.testing.assert_array_equal([obs for obs, *_ in steps], [obs for obs, *_ in plain])
    np.testing.assert_array_equal([r for _, r, *_ in steps], scored.rewards)
    assert [info["description"] for *_, info in steps] == scored.sentences
    assert wrapped.scorer.requests < 60  # the sentence cache answered the repeats
    wrapped.close()


def test_the_cache_changes_no_reward_and_a_spec_id_works_as_a_spec(embedder_url: str) -> None:
    cached = SemanticReward(gym.make("Pendulum-v1"), PENDULUM, url=embedder_url)
    uncached = SemanticReward(gym.make("Pendulum-v1"), cached.spec_id, url=embedder_url, cache=False)
    a, b = rollout(cached, 80, seed=3), rollout(uncached, 80, seed=3)
    np.testing.assert_array_equal([r for _, r, *_ in a], [r for _, r, *_ in b])
    assert uncached.scorer.requests == 80 and cached.scorer.requests < 80
    cached.close()
    uncached.close()


def test_the_vector_wrapper_sends_one_request_per_step(embedder_url: str) -> None:
    envs = SemanticRewardVector(
        gym.make_vec("Pendulum-v1", num_envs=4, vectorization_mode="sync"), PENDULUM, url=embedder_url, cache=False
    )
    envs.reset(seed=0)
    envs.action_space.seed(0)
    before = envs.client.calls
    rewards, physical, resets = [], [], 0
    for _ in range(205):  # Pendulum truncates at 200: step 201 is the autoreset step of every env
        _, reward, terminated, truncated, infos = envs.step(envs.action_space.sample())
        rewards.append(reward)
        physical.append(infos["physical_reward"])
        resets += bool(np.all(np.logical_or(terminated, truncated)))
    assert resets == 1
    assert envs.client.calls - before == 204  # one per step; the autoreset step is no transition and asks nothing
    rewards, physical = np.array(rewards), np.array(physical)
    np.testing.assert_array_equal(rewards[200], physical[200])  # the env's own 0 on the reset step
    assert np.all(physical[200] == 0) and not np.allclose(rewards[:200], physical[:200])
    assert np.all(np.abs(rewards[:200]) <= 1.0)
    envs.close()
