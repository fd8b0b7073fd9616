"""The lab's states: a grid over the task's state box, and states from seeded rollouts of random, zero-action
and trained policies, each with its physical reward."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from linguafluid.sim.state_boxes import StateBox
from linguafluid.trainer.config import TaskConfig
from linguafluid.trainer.envs import make_env
from linguafluid.trainer.evaluate import episode_steps, load_policy
from tqdm import tqdm

ROLLOUT_POLICIES = ("random", "zero")


@dataclass
class StateSample:
    obs: np.ndarray
    info: dict[str, Any]
    physical: float
    policy: str  # "grid", "random", "zero", "trained"
    point: dict[str, float] | None = None  # the state box coordinates, for grid states


def box_samples(box: StateBox, per_axis: int) -> list[StateSample]:
    """A regular grid of `per_axis` points per coordinate over the box (41 x 41 for the pendulum by default),
    then the rest state and the goal, in that order (the attractor check reads them there)."""
    axes = {name: np.linspace(low, high, per_axis) for name, (low, high) in box.ranges.items()}
    points = [
        {name: float(v) for name, v in zip(axes, values, strict=True)} for values in itertools.product(*axes.values())
    ]
    samples = []
    for point in [*points, dict(box.rest), dict(box.goal)]:
        obs, info, physical = box.point(point)
        samples.append(StateSample(obs, info, physical, "grid", point))
    return samples


def collect_states(
    config: TaskConfig,
    count: int,
    *,
    policies: tuple[str, ...] = ROLLOUT_POLICIES,
    run: Path | None = None,
    seed: int = 0,
) -> list[StateSample]:
    """About `count` states, shared among the policies, from seeded episodes."""
    env = make_env(config)
    env.action_space.seed(seed)
    actors: dict[str, Any] = {
        "random": lambda obs: env.action_space.sample(),
        "zero": lambda obs: np.zeros(env.action_space.shape, dtype=env.action_space.dtype),
    }
    chosen = list(policies)
    if run is not None:
        model = load_policy(run / "model.zip")
        actors["trained"] = lambda obs: model.predict(obs, deterministic=True)[0]
        chosen.append("trained")
    samples: list[StateSample] = []
    per_policy = math.ceil(count / len(chosen))
    episode = 0
    bar = tqdm(total=per_policy * len(chosen), desc=f"collecting {config.task} states", unit="state", disable=None)
    try:
        for policy in chosen:
            collected = 0
            while collected < per_policy:
                for step in episode_steps(env, actors[policy], seed + episode):
                    samples.append(StateSample(step.obs, step.info, step.reward, policy))
                    collected += 1
                    bar.update()
                    if collected >= per_policy:
                        break
                episode += 1
    finally:
        bar.close()
        env.close()
    return samples


def policies_in(samples: list[StateSample]) -> list[str]:
    """The rollout policies among the samples, in the order they were collected."""
    return [p for p in dict.fromkeys(s.policy for s in samples) if p != "grid"]
