"""The drag task's targets on one deterministic episode of a cylinder policy (issue "The drag task for real").

The physical return, the late C_P (the mean over the last 10 control steps), and the policy's actions in xi: mean,
range, and the share of steps within 1% of the range of a bound. `studies/cylinder_checkpoints.py` scores
checkpoints with it; the slow test of the committed v2 runs checks the targets with it.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
from linguafluid.sim.trace import RolloutTrace
from linguafluid.trainer.config import load_config
from linguafluid.trainer.envs import make_env
from linguafluid.trainer.evaluate import load_policy, rollout
from linguafluid.trainer.vecenvs.unit_actions import UnitActionWrapper, box_to_unit
from stable_baselines3 import PPO

TAIL = 10  # the "late C_P": the mean over the last 10 control steps
AT_BOUND = 0.01  # an action within 1% of the range of a bound counts as at it


def episode_scores(trace: RolloutTrace, low: float, high: float) -> dict[str, float]:
    """The scores of a rollout's trace (`linguafluid.trainer.evaluate.rollout`) in an env whose xi spans [low, high]."""
    actions = np.concatenate([np.ravel(a) for a in trace.action])
    near = AT_BOUND * (high - low)
    cp = np.array([info["C_P"] for info in trace.info])
    return {
        "return": float(np.sum(trace.physical)),
        "late_cp": float(cp[-TAIL:].mean()),
        "xi_mean": float(actions.mean()),
        "xi_min": float(actions.min()),
        "xi_max": float(actions.max()),
        "at_bound": float(np.mean((actions <= low + near) | (actions >= high - near))),
    }


class HoldAfter:
    """A policy's first `steps` actions of an episode, then `action` (as the policy would give it) at every step:
    the policy's opening followed by a constant hold. One episode per instance."""

    def __init__(self, model: PPO, steps: int, action: np.ndarray) -> None:
        self.model, self.steps, self.action, self.taken = model, steps, action, 0

    def predict(self, obs: np.ndarray, deterministic: bool = True) -> tuple[np.ndarray, None]:
        self.taken += 1
        if self.taken <= self.steps:
            return self.model.predict(obs, deterministic=deterministic)[0], None
        return self.action, None


def held_action(env: gym.Env, xi: float) -> np.ndarray:
    """The action that holds xi on every actuator, in the units the policy acts in (the unit box where the env
    rescales actions)."""
    space = env.env_space if isinstance(env, UnitActionWrapper) else env.action_space
    if not space.low.min() <= xi <= space.high.max():
        raise ValueError(f"xi = {xi:g} is outside the action range [{space.low.min():g}, {space.high.max():g}]")
    held = np.full(space.shape, xi, dtype=space.dtype)
    return box_to_unit(held, space) if isinstance(env, UnitActionWrapper) else held


def score_policy(
    run: Path, policy: Path, xi0: float, hold: tuple[int, float] | None = None
) -> tuple[dict[str, float], dict]:
    """One deterministic episode of `policy` (model.zip or a checkpoint) in the run's env from the warm-up xi0:
    its scores, and its trace (with the last state's picture). hold = (k, xi): the policy acts for the first k
    control steps, then xi is held to the end."""
    config = load_config(run / "config.yaml")
    env = make_env(config, xi0=xi0)
    try:
        model = load_policy(policy)
        if hold is not None:
            steps, xi = hold
            model = HoldAfter(model, steps, held_action(env, xi))
        trace = rollout(model, env, seed=0, frame=config.sim_task.frame)
    finally:
        env.close()
    space = env.unwrapped.action_space
    return episode_scores(trace, space.low.item(), space.high.item()), trace
