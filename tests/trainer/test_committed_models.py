"""Every committed policy loads with plain Stable-Baselines3, as a user would load it: no LinguaFluid buffer class,
no reward source, no custom objects."""

from __future__ import annotations

from pathlib import Path

import pytest
from stable_baselines3 import PPO

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results"
MODELS = sorted(RESULTS.rglob("model.zip"))


def test_there_are_committed_models() -> None:
    assert len(MODELS) >= 40


@pytest.mark.parametrize("path", MODELS, ids=lambda p: str(p.parent.relative_to(RESULTS)))
def test_a_committed_model_loads_with_plain_ppo(path: Path) -> None:
    model = PPO.load(path, device="cpu")
    assert model.num_timesteps > 0 and model.policy is not None
