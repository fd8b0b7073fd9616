"""Quantities that read the action (`action`, `action[i]`, vector functions over it), bit for bit the same sentence
and reward in each place that computes one: the template state by state and by columns, the spec route, /check and
/v1/proposals over real HTTP to a real embedder (MiniLM), the client's wrappers and the trainer's reward wrapper.
A state sent without its action, where the template reads it, is a 422 naming the quantity."""

from __future__ import annotations

import json
import math

import gymnasium as gym
import httpx
import numpy as np
import pytest
from linguafluid.client import RewardClient, SemanticReward, SemanticRewardVector
from linguafluid.spec import RewardSpec
from linguafluid.spec.scorer import SpecScorer
from linguafluid.spec.templates import StateTemplate, TemplateError
from linguafluid.trainer.reward import SemanticRewardVecEnv
from linguafluid.trainer.vecenvs.unit_actions import UnitActionVecEnv, unit_to_box
from stable_baselines3.common.vec_env import DummyVecEnv

EFFORT = {
    "goal": "The pendulum is upright and the torque is small",
    "template": {
        "format": "The angle is {angle:.2f}, the torque {push} and the effort {effort:.3f}",
        "quantities": {"angle": "atan2(obs[1], obs[0])", "torque": "action[0]", "effort": "mean(action ** 2)"},
        "labels": {
            "push": {"of": "torque", "edges": [-0.5, 0.5], "names": ["pushes left", "is slack", "pushes right"]}
        },
    },
}
SPEC = RewardSpec.model_validate(EFFORT)


def pendulum_steps(count: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray, list[float]]:
    """Observations after each of `count` random steps, the actions that reached them (float32, as SB3 gives them)
    and the env's rewards."""
    env = gym.make("Pendulum-v1")
    env.reset(seed=seed)
    env.action_space.seed(seed)
    observations, actions, rewards = [], [], []
    for _ in range(count):
        action = env.action_space.sample()
        obs, reward, *_ = env.step(action)
        observations.append(obs)
        actions.append(action)
        rewards.append(float(reward))
    return np.array(observations), np.array(actions), rewards


def test_a_template_reads_the_action_by_state_and_by_columns_alike() -> None:
    template = SPEC.template.build()
    observations, actions, _ = pendulum_steps(40)
    assert template.reads_action and template.by_columns(40) is False  # mean() keeps it state by state
    one_by_one = [template.describe(o, {}, a) for o, a in zip(observations, actions, strict=True)]
    assert template.describe_many(observations, None, actions) == one_by_one
    assert len(set(one_by_one)) > 20
    push = {"of": "t", "edges": [-0.5, 0.5], "names": ["left", "slack", "right"]}
    columns = StateTemplate("torque {t:.4f} {p}", {"t": "action[0] * obs[2]"}, {"p": push})
    by_rows = [columns.describe(o, {}, a) for o, a in zip(observations, actions, strict=True)]
    assert columns.by_columns(40) and columns.describe_many(observations, None, actions) == by_rows
    discrete = StateTemplate("push {a:.0f}", {"a": "action[0]"})
    assert discrete.describe_many(np.zeros((2, 4)), None, np.array([0, 1])) == ["push 0", "push 1"]
    with pytest.raises(TemplateError, match="quantity 'torque' reads the action"):
        template.describe(observations[0], {})


def test_the_service_reads_the_actions_bit_for_bit_as_the_client(embedder_url: str) -> None:
    observations, actions, physical = pendulum_steps(40)
    local = SPEC.template.build().describe_many(observations, None, actions)
    with RewardClient(embedder_url) as client:
        scorer = SpecScorer(SPEC, client, cache=False)
        rewards, sentences = scorer.score(observations, [{}] * 40, actions=actions)
        assert sentences == local
        cached_rewards, _ = SpecScorer(SPEC, client).score(observations, [{}] * 40, actions=actions)
        np.testing.assert_array_equal(cached_rewards, rewards)
        checked = client.check(scorer.spec_id, observations, physical, actions=actions)
        assert checked.sentences == local
        np.testing.assert_array_equal(checked.rewards, rewards)
    with httpx.Client(base_url=embedder_url, timeout=60) as http:
        rows = observations.astype(float).tolist()
        cases = [
            ({"observations": rows}, "observations[0]: quantity 'torque' reads the action"),
            ({"observations": rows, "actions": [[0.1]]}, "actions: 1 actions for 40 observations"),
            ({"observations": rows, "actions": [[0.1]] * 39 + [[math.nan]]}, "actions[39]: not finite"),
            ({"observations": rows, "actions": [[0.1]] * 39 + [[0.1, 0.2]]}, "actions: every row must have the same"),
        ]
        for body, named in cases:
            response = http.post(  # json.dumps writes NaN, as many clients do
                f"/v1/specs/{scorer.spec_id}/rewards",
                content=json.dumps(body),
                headers={"content-type": "application/json"},
            )
            assert response.status_code == 422 and named in response.text, (named, response.text[:300])


def test_proposals_take_the_actions_beside_the_observations(embedder_url: str) -> None:
    observations, actions, physical = pendulum_steps(200)
    body = {
        "goal": "The pendulum is upright and the torque is small",
        "quantities": [
            {"name": "angle", "expression": "abs(atan2(obs[1], obs[0]))", "target": 0.0},
            {"name": "effort", "expression": "mean(action ** 2)", "target": 0.0},
        ],
        "observations": observations.astype(float).tolist(),
        "physical_rewards": physical,
    }
    with httpx.Client(base_url=embedder_url, timeout=120) as http:
        refused = http.post("/v1/proposals", json=body)
        assert refused.status_code == 422 and "'effort' reads the action" in refused.text
        answer = http.post("/v1/proposals", json={**body, "actions": actions.astype(float).tolist()})
        assert answer.status_code == 200, answer.text
        numbers = next(p for p in answer.json()["proposals"] if p["name"].startswith("numbers"))
    spec = RewardSpec.model_validate(numbers["spec"])
    sentences = spec.template.build().describe_many(observations, None, actions)
    effort = [float(s.rsplit(" ", 1)[-1]) for s in sentences]
    np.testing.assert_allclose(effort, np.mean(actions.astype(np.float64) ** 2, axis=1), atol=0.005)


def test_the_wrappers_read_the_action_passed_to_step(embedder_url: str) -> None:
    observations, actions, _ = pendulum_steps(30, seed=4)
    with RewardClient(embedder_url) as client:
        expected = client.score(client.registered(SPEC).id, observations, actions=actions)
        wrapped = SemanticReward(gym.make("Pendulum-v1"), SPEC, client=client)
        wrapped.reset(seed=4)
        steps = [wrapped.step(action) for action in actions]
        assert [info["description"] for *_, info in steps] == expected.sentences
        np.testing.assert_array_equal([r for _, r, *_ in steps], expected.rewards)
        vector = SemanticRewardVector(
            gym.make_vec("Pendulum-v1", num_envs=2, vectorization_mode="sync"), SPEC, client=client
        )
        vector.reset(seed=[4, 4])
        rows = [vector.step(np.stack([a, a])) for a in actions]
        assert [infos["description"][1] for *_, infos in rows] == expected.sentences
        np.testing.assert_array_equal([r[0] for _, r, *_ in rows], expected.rewards)


def test_the_trainers_reward_reads_the_action_in_the_envs_units(embedder_url: str) -> None:
    """SB3 acts in [-1, 1] on a rescaled task: the template reads the torque the env receives, in [-2, 2]."""
    with RewardClient(embedder_url) as client:
        scorer = SpecScorer(SPEC, client)
        venv = SemanticRewardVecEnv(
            UnitActionVecEnv(DummyVecEnv([lambda: gym.make("Pendulum-v1")])), scorer, deferred=False
        )
        venv.seed(7)
        venv.reset()
        unit = np.random.default_rng(0).uniform(-1, 1, size=(25, 1, 1)).astype(np.float32)
        sentences, observations = [], []
        for action in unit:
            obs, _, _, infos = venv.step(action)
            sentences.append(infos[0]["description"])
            observations.append(obs[0])
        torque = np.array([unit_to_box(a, gym.make("Pendulum-v1").action_space) for a in unit[:, 0]])
        assert sentences == SPEC.template.build().describe_many(np.array(observations), None, torque)
        assert any("pushes" in s for s in sentences) and any("is slack" in s for s in sentences)
        venv.close()
