"""The drag task's targets on one deterministic episode of a cylinder policy (issue "The drag task for real").

The physical return, the late C_P (the mean over the last 10 control steps), and the policy's actions in xi: mean,
range, and the share of steps within 1% of the range of a bound. `bench/cylinder_checkpoints.py` scores
checkpoints with it; the slow test of the committed v2 runs checks the targets with it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from linguafluid.sim.tasks import get_task
from linguafluid.trainer.config import load_config
from linguafluid.trainer.envs import make_env
from linguafluid.trainer.evaluate import load_policy, rollout

TAIL = 10  # the "late C_P": the mean over the last 10 control steps
AT_BOUND = 0.01  # an action within 1% of the range of a bound counts as at it


def episode_scores(trace: dict, low: float, high: float) -> dict[str, float]:
    """The scores of a rollout's trace (`linguafluid.trainer.evaluate.rollout`) in an env whose xi spans [low, high]."""
    actions = np.concatenate([np.ravel(a) for a in trace["action"]])
    near = AT_BOUND * (high - low)
    cp = np.array([info["C_P"] for info in trace["info"]])
    return {
        "return": float(np.sum(trace["physical"])),
        "late_cp": float(cp[-TAIL:].mean()),
        "xi_mean": float(actions.mean()),
        "xi_min": float(actions.min()),
        "xi_max": float(actions.max()),
        "at_bound": float(np.mean((actions <= low + near) | (actions >= high - near))),
    }


def score_policy(run: Path, policy: Path, xi0: float) -> tuple[dict[str, float], dict]:
    """One deterministic episode of `policy` (model.zip or a checkpoint) in the run's env from the warm-up xi0:
    its scores, and its trace (with the last state's picture)."""
    config = load_config(run / "config.yaml")
    env = make_env(config, xi0=xi0)
    try:
        trace = rollout(load_policy(policy), env, seed=0, frame=get_task(config.task).frame)
    finally:
        env.close()
    space = env.unwrapped.action_space
    return episode_scores(trace, space.low.item(), space.high.item()), trace
