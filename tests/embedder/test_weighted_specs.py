"""Weighted specs over real HTTP (a real embedder process, MiniLM): the rewards are the parts' own rewards weighted
and summed, bit for bit, at the service, in the client's scorer, in the trainer's wrapper and in the gymnasium
wrapper; the id is canonical; a bad weighted spec is refused naming its field, and a stored one survives a
restart."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import httpx
import numpy as np
import pytest
import yaml
from linguafluid.client import RewardClient, SemanticReward
from linguafluid.embedder.specs import SpecRegistry
from linguafluid.spec import RewardSpec, WeightedSpec
from linguafluid.spec.quantities import Quantity
from linguafluid.spec.scorer import SpecScorer
from linguafluid.spec.weighted import PART_SEPARATOR, load_spec, served_by
from linguafluid.trainer.config import TaskConfig, load_config
from linguafluid.trainer.reward import SemanticRewardVecEnv
from stable_baselines3.common.vec_env import DummyVecEnv

ROOT = Path(__file__).resolve().parents[2]
PENDULUM = ROOT / "configs" / "pendulum.yaml"
SPEED = {"format": "The pendulum turns at {speed:.1f} radians a second", "quantities": {"speed": "abs(obs[2])"}}


def pendulum_parts() -> tuple[RewardSpec, RewardSpec]:
    """The shipped pendulum reward, and a plain-number speed part with its own goal and a contrast."""
    angle = load_spec(PENDULUM)
    assert isinstance(angle, RewardSpec)
    speed = RewardSpec(
        goal="The pendulum turns at 0.0 radians a second",
        template=SPEED,
        transform={"kind": "contrast", "baseline": "The pendulum turns at 8.0 radians a second"},
    )
    return angle, speed


def weighted(angle_weight: float = 0.8, speed_weight: float = 0.2) -> WeightedSpec:
    angle, speed = pendulum_parts()
    return WeightedSpec(parts=[{"weight": angle_weight, "spec": angle}, {"weight": speed_weight, "spec": speed}])


def pendulum_states(steps: int = 150, seed: int = 0) -> np.ndarray:
    env = gym.make("Pendulum-v1")
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    states = [obs]
    for _ in range(steps - 1):
        obs, *_ = env.step(env.action_space.sample())
        states.append(obs)
    return np.array(states)


def test_the_id_is_canonical_and_pins_the_model(embedder_url: str) -> None:
    angle, speed = pendulum_parts()
    forwards = WeightedSpec(parts=[{"weight": 0.8, "spec": angle}, {"weight": 0.2, "spec": speed}])
    backwards = WeightedSpec(parts=[{"weight": 0.2, "spec": speed}, {"weight": 0.8, "spec": angle}])
    assert forwards.id == backwards.id  # the same sum in another order
    assert len({forwards.id, weighted(0.7, 0.3).id, angle.id, speed.id}) == 4
    with RewardClient(embedder_url) as client:
        record = client.registered(backwards)
        assert record.id == served_by(forwards, "all-MiniLM-L6-v2").id
        assert client.registered(forwards).id == record.id  # idempotent
        assert isinstance(client.spec(record.id), WeightedSpec)
        assert record.id in client.specs()


def test_the_rewards_are_the_parts_weighted_sum_bit_for_bit(embedder_url: str) -> None:
    spec = weighted()
    states = pendulum_states()
    with RewardClient(embedder_url) as client:
        record = client.registered(spec)
        stored = record.spec
        assert isinstance(stored, WeightedSpec)
        parts = [client.score(client.register(part.spec), states) for part in stored.parts]
        expected = stored.parts[0].weight * parts[0].rewards + stored.parts[1].weight * parts[1].rewards
        served = client.score(record.id, states)
        np.testing.assert_array_equal(served.rewards, expected)
        assert served.sentences == [
            PART_SEPARATOR.join(pair) for pair in zip(*(p.sentences for p in parts), strict=True)
        ]
        assert np.ptp(served.rewards) > 0.05  # a reward that moves with the state, not a constant

        scorer = SpecScorer(spec, client)
        first, _ = scorer.score(states, [{} for _ in states])
        again, _ = scorer.score(states, [{} for _ in states])  # from the sentence cache
        np.testing.assert_array_equal(first, expected)
        np.testing.assert_array_equal(again, expected)
        assert scorer.cache_hit_rate is not None and scorer.cache_hit_rate >= 0.5  # the second pass, at least

        physical = -(np.arctan2(states[:, 1], states[:, 0]) ** 2) - 0.1 * states[:, 2] ** 2
        checked = client.check(record.id, states, physical_rewards=physical)
        np.testing.assert_array_equal(checked.rewards, expected)
        assert checked.kendall_tau is not None and checked.kendall_tau > 0.3  # the sum ranks as the env's reward


def test_the_trainer_and_the_gymnasium_wrapper_train_on_a_weighted_config(embedder_url: str, tmp_path: Path) -> None:
    raw = yaml.safe_load(PENDULUM.read_text())
    template, transform = raw.pop("template"), raw.pop("reward_transform")
    speed = {"goal": "The pendulum turns at 0.0 radians a second", "template": SPEED}
    raw["reward_parts"] = [
        {"weight": 0.8, "template": template, "reward_transform": transform},
        {"weight": 0.2, **speed},
    ]
    speed_spec = pendulum_parts()[1]
    raw["reward_parts"][1]["reward_transform"] = speed_spec.transform.model_dump(exclude_none=True)
    config = TaskConfig.model_validate(raw)
    assert config.reward_spec().id == weighted().id  # the config and the spec are one reward

    with RewardClient(embedder_url) as client:
        venv = DummyVecEnv([lambda: gym.make("Pendulum-v1")])
        venv.seed(5)
        wrapper = SemanticRewardVecEnv(venv, SpecScorer(config.reward_spec(), client), deferred=False)
        wrapper.reset()
        steps = [wrapper.step(np.array([[0.5]], np.float32)) for _ in range(40)]
        trained = np.array([float(reward[0]) for _, reward, _, _ in steps])
        states = np.array([infos[0]["terminal_observation"] if done[0] else obs[0] for obs, _, done, infos in steps])
        served = client.score(wrapper.scorer.spec_id, states).rewards
        np.testing.assert_array_equal(trained, served.astype(np.float32))  # SB3's buffers hold float32 rewards
        wrapper.close()

    path = tmp_path / "weighted.yaml"
    path.write_text(yaml.safe_dump(raw))
    env = SemanticReward(gym.make("Pendulum-v1"), path, url=embedder_url)
    env.reset(seed=1)
    env.action_space.seed(1)
    rewards, observations = [], []
    for _ in range(30):
        obs, reward, *_ = env.step(env.action_space.sample())
        rewards.append(reward)
        observations.append(obs)
    with RewardClient(embedder_url) as client:
        np.testing.assert_array_equal(rewards, client.score(env.spec_id, observations).rewards)
    env.close()


def test_a_proposed_weighted_spec_scores_as_it_was_judged(embedder_url: str) -> None:
    """POST /v1/proposals fits weights between one-quantity parts; the spec it returns, registered and checked on
    the same samples, gives the same figures: what was judged is what trains."""
    states = pendulum_states(300, seed=2)
    angle = np.arctan2(states[:, 1], states[:, 0])
    physical = -(angle**2) - 0.1 * states[:, 2] ** 2  # Pendulum's own cost, without the action
    quantities = [Quantity("angle", "abs(atan2(obs[1], obs[0]))", 0.0), Quantity("speed", "abs(obs[2])", 0.0)]
    with RewardClient(embedder_url, timeout_s=600) as client:
        proposed = client.propose("The pendulum is upright and still", quantities, states, physical)
        weighted_ones = [p for p in proposed.proposals if isinstance(p.spec, WeightedSpec)]
        assert len(weighted_ones) >= 6
        best = weighted_ones[0]
        assert best.unexplained_by_parts is not None and 0 <= best.unexplained_by_parts < 1
        assert sum(part.weight for part in best.spec.parts) == pytest.approx(1.0, abs=1e-3)
        assert client.register(best.spec) == best.id
        checked = client.check(best.id, states, physical_rewards=physical)
    assert checked.kendall_tau == best.kendall_tau and checked.spread == best.spread
    assert checked.verdict == best.verdict


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda body: body["parts"][0].update(weight=0), "parts.0.weight"),
        (lambda body: body["parts"].pop(), "parts"),
        (lambda body: body["parts"][1].update(spec=body["parts"][0]["spec"]), "a spec appears twice"),
        (lambda body: body["parts"][1]["spec"].update(model="all-mpnet-base-v2"), "one model scores every part"),
        (lambda body: body["parts"][0]["spec"].update(goal="   "), "parts[0].spec.goal[0]: empty text"),
        (lambda body: body["parts"][0].update(weight="0.5"), "parts.0.weight"),
    ],
)
def test_a_bad_weighted_spec_is_refused_naming_what_is_wrong(embedder_url: str, change: object, field: str) -> None:
    body = weighted().model_dump(exclude_none=True)
    change(body)  # type: ignore[operator]
    answer = httpx.post(f"{embedder_url}/v1/specs", json=body, timeout=30)
    assert answer.status_code == 422, answer.text
    assert field in answer.json()["error"]["message"]


def test_a_stored_weighted_spec_survives_a_restart(tmp_path: Path) -> None:
    spec = served_by(weighted(), "all-MiniLM-L6-v2")
    entry, new = SpecRegistry(tmp_path, max_specs=10).add(spec, "someone")
    assert new and entry.weights == (spec.parts[0].weight, spec.parts[1].weight)
    again = SpecRegistry(tmp_path, max_specs=10).get(spec.id)
    assert again is not None and again.spec == spec and [p.id for p in again.parts] == [p.spec.id for p in spec.parts]


def test_a_config_with_parts_and_a_template_is_refused() -> None:
    raw = yaml.safe_load(PENDULUM.read_text())
    raw["reward_parts"] = [{"weight": 1.0, "template": SPEED}, {"weight": 2.0, "template": raw["template"]}]
    with pytest.raises(ValueError, match="reward_parts replaces template"):
        TaskConfig.model_validate(raw)
    raw.pop("template")
    raw.pop("goal")
    with pytest.raises(ValueError, match="there is none"):
        TaskConfig.model_validate(raw)
    assert load_config(PENDULUM).reward_parts is None


def test_the_prompt_lab_refuses_a_weighted_config_in_one_line() -> None:
    from linguafluid.trainer.config import ConfigError
    from linguafluid.trainer.prompts.candidates import CandidateSpec

    raw = yaml.safe_load(PENDULUM.read_text())
    raw.pop("reward_transform")
    raw["reward_parts"] = [{"weight": 0.8, "template": raw.pop("template")}, {"weight": 0.2, "template": SPEED}]
    with pytest.raises(ConfigError, match=r"reward_parts: judge its weighted spec with POST /v1/specs/\{id\}/check"):
        CandidateSpec.of_config(TaskConfig.model_validate(raw))
