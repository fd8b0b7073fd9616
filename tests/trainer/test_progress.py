"""The trainer's progress message, and when it is published (tests/dashboard follows it over real Zenoh)."""

from __future__ import annotations

import math

import pytest
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.trainer.progress import ProgressPublisher, progress_message


def test_local_training_without_an_endpoint_publishes_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("LF_ZENOH_CONNECT", raising=False)
    assert ProgressPublisher.open("run", connect=None, local=True) is None


def test_figures_that_do_not_exist_yet_are_nan_and_the_message_round_trips() -> None:
    message = progress_message(
        run="pendulum__physical__0__20261213-000000",
        task="pendulum",
        reward="physical",
        steps=2048,
        total_steps=10_000,
        steps_per_second=512.0,
        returns=[],
        semantic_reward=None,
        explained_variance=None,
        cache_hit_rate=None,
    )
    wire = pb.TrainerProgress.FromString(message.SerializeToString())
    assert wire.steps == 2048 and wire.total_steps == 10_000 and wire.reward == "physical"
    assert all(math.isnan(x) for x in (wire.physical_return, wire.semantic_reward, wire.cache_hit_rate))
    semantic = progress_message(
        run="r",
        task="burgers",
        reward="semantic",
        steps=1,
        total_steps=2,
        steps_per_second=1.0,
        returns=[-4.0, -6.0],
        semantic_reward=0.5,
        explained_variance=0.25,
        cache_hit_rate=0.9,
        samples=[("The fluid is calm", 0.8, -0.05)],
    )
    assert semantic.physical_return == -5.0 and semantic.explained_variance == 0.25
    assert [(s.sentence, s.semantic_reward, s.physical_reward) for s in semantic.samples] == [
        ("The fluid is calm", 0.8, -0.05)
    ]
