"""Rescaled actions: the policy acts in [-1, 1]^n, the env receives its own units, in training and evaluation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from linguafluid.trainer.config import load_config
from linguafluid.trainer.envs import make_env, make_vec_env
from linguafluid.trainer.vecenvs.unit_actions import UnitActionWrapper, unit_to_box

ROOT = Path(__file__).resolve().parents[2]
PLAIN = load_config(ROOT / "configs" / "burgers.yaml")
BURGERS = PLAIN.model_copy(update={"env": PLAIN.env.model_copy(update={"rescale_actions": True})})


def test_unit_actions_map_affinely_onto_the_box() -> None:
    env = make_env(BURGERS)
    box = env.unwrapped.action_space
    assert isinstance(env, UnitActionWrapper) and np.all(env.action_space.low == -1) and np.all(box.high == 10)
    np.testing.assert_allclose(
        unit_to_box(np.array([-1, 0, 1, 0.5, -0.5, 1, 1, 1]), box), [-10, 0, 10, 5, -5, 10, 10, 10]
    )
    np.testing.assert_allclose(unit_to_box(np.full(8, 3.0), box), np.full(8, 10.0))  # clipped first


def test_training_and_evaluation_envs_step_the_same_physics() -> None:
    """The vector env of training and the single env of evaluation give the same trajectory for the same actions."""
    venv = make_vec_env(BURGERS, local=True, n_envs=1)
    single = make_env(BURGERS)
    venv.seed(3)
    vec_obs = venv.reset()
    obs, _ = single.reset(seed=3)
    np.testing.assert_allclose(vec_obs[0], obs)
    actions = np.random.default_rng(0).uniform(-1, 1, (5, 8)).astype(np.float32)
    for action in actions:
        vec_obs, _, _, _ = venv.step(action[None])
        obs, *_ = single.step(action)
        np.testing.assert_allclose(vec_obs[0], obs, rtol=1e-6)
    assert venv.action_space == single.action_space
    # a unit action of 0.5 is the physical 5.0 of the env without rescaling
    unrescaled = make_env(PLAIN)
    unrescaled.reset(seed=4)
    single.reset(seed=4)
    np.testing.assert_allclose(single.step(np.full(8, 0.5))[0], unrescaled.step(np.full(8, 5.0))[0])
