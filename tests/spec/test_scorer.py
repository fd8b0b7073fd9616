"""The one scorer's logic around the service: what it sends, what its exact cache answers, what a terminal step
scores. The service here is a stand-in that describes states with the spec's own template (as the embedder does)
and scores each sentence by its length; the real service path is tests/embedder/test_specs.py and the trainer's."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from linguafluid.spec import RewardSpec
from linguafluid.spec.scorer import SpecScorer, numeric_info, reached_state

SPEC = RewardSpec.model_validate(
    {
        "goal": "The pendulum is upright",
        "template": {"format": "angle {a:.1f}, drag {d:.1f}", "quantities": {"a": "obs[0]", "d": 'info["drag"]'}},
    }
)


@dataclass
class Scored:
    rewards: np.ndarray
    sentences: list[str]


class LengthService:
    """Registers specs under their content id; scores a state by the length of its sentence (optionally garbled)."""

    def __init__(self, garble: bool = False) -> None:
        self.batches: list[int] = []
        self.infos_sent: list[list[dict]] = []
        self.actions_sent: list[object] = []
        self.garble = garble
        self.spec_registered = SPEC

    def registered(self, spec: RewardSpec) -> Scored:
        record = type("Record", (), {})()
        record.id, record.spec = spec.id, spec
        self.spec_registered = spec
        return record

    def spec(self, spec_id: str) -> RewardSpec:
        assert spec_id == SPEC.id
        return SPEC

    def score(self, spec_id: str, observations: list, infos: list | None, actions: object = None) -> Scored:
        self.batches.append(len(observations))
        self.infos_sent.append(list(infos or []))
        self.actions_sent.append(actions)
        template = self.spec_registered.template.build()
        sentences = template.describe_many(np.asarray(observations), infos or [{}] * len(observations), actions)
        if self.garble:
            sentences = [s.upper() for s in sentences]
        return Scored(np.array([float(len(s)) for s in sentences]), sentences)

    def close(self) -> None:
        pass


def test_each_new_sentence_is_sent_once_and_the_rest_come_from_the_cache() -> None:
    service = LengthService()
    scorer = SpecScorer(SPEC, service)
    observations = np.array([[0.0], [0.01], [1.0], [0.02]])  # rows 0, 1 and 3 write the same sentence
    infos = [{"drag": 2.0}] * 4
    rewards, sentences = scorer.score(observations, infos)
    assert service.batches == [2] and sentences[0] == sentences[1] == sentences[3] != sentences[2]
    np.testing.assert_array_equal(rewards, [len(s) for s in sentences])
    again, _ = scorer.score(observations[::-1], infos)
    assert service.batches == [2] and scorer.requests == 1  # nothing new: no request
    np.testing.assert_array_equal(again, rewards[::-1])
    assert scorer.cache_hit_rate == 1 - 2 / 8


def test_a_service_that_describes_otherwise_turns_the_cache_off_and_its_own_sentences_are_returned() -> None:
    service = LengthService(garble=True)
    scorer = SpecScorer(SPEC, service)
    rewards, sentences = scorer.score(np.array([[0.0], [1.0]]), [{"drag": 1.0}] * 2)
    assert scorer.cache is None and sentences == ["ANGLE 0.0, DRAG 1.0", "ANGLE 1.0, DRAG 1.0"]
    np.testing.assert_array_equal(rewards, [19.0, 19.0])
    assert service.batches == [2, 2]  # asked again, every state sent


def test_a_spec_given_by_id_is_fetched_and_only_the_numbers_a_template_reads_are_sent() -> None:
    service = LengthService()
    scorer = SpecScorer(SPEC.id, service)
    info = {"drag": np.float32(3.0), "terminal_observation": np.zeros(3), "name": "x", "episode": {"r": 1.0}}
    scorer.score([np.array([0.5])], [info])
    assert scorer.spec == SPEC and service.infos_sent == [[{"drag": 3.0}]]
    assert numeric_info({"field": np.zeros(5000), "_mask": True, "value": [1, 2]}) == {"value": [1.0, 2.0]}


def test_the_state_a_step_reached_is_the_last_observation_where_the_step_ended_the_episode() -> None:
    last, first_of_next = np.array([3.0]), np.array([0.0])
    assert (
        reached_state(first_of_next, True, last) is not first_of_next
        and reached_state(first_of_next, True, last)[0] == 3
    )
    assert reached_state(first_of_next, False, last)[0] == 0.0  # a step that ended nothing reached its observation
    assert reached_state(first_of_next, True, None)[0] == 0.0  # nothing kept: the observation is the state


def test_the_actions_go_to_the_service_only_where_the_template_reads_them() -> None:
    effort = RewardSpec.model_validate(
        {"goal": "Calm", "template": {"format": "effort {e:.2f}", "quantities": {"e": "mean(action ** 2)"}}}
    )
    service = LengthService()
    scorer = SpecScorer(effort, service)
    observations, actions = np.zeros((3, 2)), np.array([[0.5, 0.5], [1.0, 0.0], [0.5, 0.5]], np.float32)
    rewards, sentences = scorer.score(observations, [{}] * 3, actions=actions)
    assert sentences == ["effort 0.25", "effort 0.50", "effort 0.25"]
    assert rewards.tolist() == [11.0, 11.0, 11.0]  # the stand-in's reward: the sentence's length
    np.testing.assert_array_equal(service.actions_sent[0], [[0.5, 0.5], [1.0, 0.0]])  # one per new sentence
    plain = LengthService()
    SpecScorer(SPEC, plain).score(observations, [{"drag": 1.0}] * 3, actions=actions)
    assert plain.actions_sent == [None]
