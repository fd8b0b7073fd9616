"""Every committed policy loads with plain Stable-Baselines3, as a user would load it (no LinguaFluid buffer class,
no reward source, no custom objects), and acts as it did when it was recorded: its deterministic actions on 8
observations drawn from its own observation space (seed 0) match `committed_actions.json` to 1e-4. A zip replaced,
truncated or loaded differently by a new SB3 or torch fails here by name.

After committing a new run: `python -m tests.trainer.test_committed_models --record` adds its actions (and keeps the
others')."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from stable_baselines3 import PPO

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results"
MODELS = sorted(RESULTS.rglob("model.zip"))
RECORDED = Path(__file__).with_name("committed_actions.json")
OBSERVATIONS = 8


def _name(path: Path) -> str:
    return str(path.parent.relative_to(RESULTS))


def actions_of(model: PPO) -> tuple[np.ndarray, np.ndarray]:
    """(observations, deterministic actions): observations from the model's own space, seeded, clipped to +-10 where
    the space is unbounded (a pendulum's or a flow's states, not infinities)."""
    space = model.observation_space
    rng = np.random.default_rng(0)
    low, high = np.maximum(space.low, -10.0), np.minimum(space.high, 10.0)
    observations = rng.uniform(low, high, (OBSERVATIONS, *space.shape)).astype(space.dtype)
    actions, _ = model.predict(observations, deterministic=True)
    return observations, np.asarray(actions, dtype=np.float64)


def test_there_are_committed_models_and_each_has_recorded_actions() -> None:
    recorded = json.loads(RECORDED.read_text())
    assert len(MODELS) >= 40
    missing = [_name(path) for path in MODELS if _name(path) not in recorded]
    assert not missing, f"record their actions: python -m tests.trainer.test_committed_models --record ({missing})"


@pytest.mark.parametrize("path", MODELS, ids=_name)
def test_a_committed_model_loads_with_plain_ppo_and_acts_as_recorded(path: Path) -> None:
    model = PPO.load(path, device="cpu")
    assert model.num_timesteps > 0
    _, actions = actions_of(model)
    expected = np.asarray(json.loads(RECORDED.read_text())[_name(path)], dtype=np.float64)
    np.testing.assert_allclose(actions, expected, rtol=1e-4, atol=1e-4)


if __name__ == "__main__" and sys.argv[1:] == ["--record"]:
    recorded = json.loads(RECORDED.read_text()) if RECORDED.exists() else {}
    for path in MODELS:
        recorded.setdefault(_name(path), actions_of(PPO.load(path, device="cpu"))[1].tolist())
    RECORDED.write_text(json.dumps(recorded, indent=1, sort_keys=True) + "\n")
    print(f"{len(recorded)} models' actions in {RECORDED}")
