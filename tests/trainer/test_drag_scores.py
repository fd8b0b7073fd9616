"""A policy's opening, then a constant hold (`HoldAfter`, the phases bench's --then): the first k actions are the
policy's own, every later one the held action, in the units the policy acts in."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from linguafluid.trainer.config import load_config
from linguafluid.trainer.envs import make_env
from linguafluid.trainer.evaluate import load_policy, rollout
from linguafluid.trainer.vecenvs.unit_actions import box_to_unit, unit_to_box

from studies.drag_scores import HoldAfter, held_action

ROOT = Path(__file__).resolve().parents[2]
PENDULUM_RUN = ROOT / "docs" / "results" / "pendulum__physical__0__20261213-091336"
BURGERS = load_config(ROOT / "configs" / "burgers.yaml")


def test_a_hold_keeps_the_policys_opening_then_holds_the_action() -> None:
    env = make_env(load_config(PENDULUM_RUN / "config.yaml"))  # a committed policy, actions in the env's units
    model = load_policy(PENDULUM_RUN / "model.zip")
    plain = rollout(model, env, seed=0)
    hybrid = rollout(HoldAfter(model, 5, held_action(env, 1.5)), env, seed=0)
    np.testing.assert_array_equal(np.ravel(hybrid.action[:5]), np.ravel(plain.action[:5]))
    assert {float(a[0]) for a in hybrid.action[5:]} == {1.5}
    assert len(hybrid.action) == len(plain.action)  # the whole episode
    assert not np.allclose(np.ravel(plain.action[5:]), 1.5)  # the policy itself does not hold 1.5


def test_the_held_action_is_in_the_units_the_policy_acts_in() -> None:
    rescaled = make_env(BURGERS.model_copy(update={"env": BURGERS.env.model_copy(update={"rescale_actions": True})}))
    np.testing.assert_allclose(held_action(rescaled, 5.0), np.full(8, 0.5))  # 5 of [-10, 10] is 0.5 of [-1, 1]
    np.testing.assert_allclose(held_action(make_env(BURGERS), 5.0), np.full(8, 5.0))
    with pytest.raises(ValueError, match=r"xi = 12 is outside the action range \[-10, 10\]"):
        held_action(rescaled, 12.0)
    box = rescaled.env_space
    unit = np.linspace(-1, 1, 8)
    np.testing.assert_allclose(box_to_unit(unit_to_box(unit, box), box), unit, atol=1e-6)
