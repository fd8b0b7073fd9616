"""The lab's states: a grid over the task's state box, and states from seeded rollouts of random, zero-action,
held-random and trained policies, each with its physical reward and whether its step ended the episode."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from linguafluid.sim.state_boxes import StateBox
from linguafluid.trainer.config import TaskConfig
from linguafluid.trainer.envs import make_env
from linguafluid.trainer.evaluate import env_action, episode_steps, load_policy
from tqdm import tqdm

ROLLOUT_POLICIES = ("random", "zero")
# A random action held for a random number of steps (mean HOLD_STEPS): it drifts much further than per-step noise,
# far enough to reach MountainCar's flag or Acrobot's bar now and then, so rollouts show how an env terminates.
HOLD_STEPS = 8  # Acrobot and MountainCarContinuous reach their goals most often from 10,000 steps at 8 (of 4-50)


@dataclass
class StateSample:
    obs: np.ndarray
    info: dict[str, Any]
    physical: float
    policy: str  # "grid", "random", "zero", "held", "trained"
    point: dict[str, float] | None = None  # the state box coordinates, for grid states
    terminated: bool = False  # this step ended its episode before the time limit
    action: Any = None  # the action that reached the state, in the env's units (the zero action for grid states)


def box_samples(box: StateBox, per_axis: int, action: Any = None) -> list[StateSample]:
    """A regular grid of `per_axis` points per coordinate over the box (41 x 41 for the pendulum by default),
    then the rest state and the goal, in that order (the attractor check reads them there); `action`: what each
    is taken to be reached by, for a template that reads it (the zero action: `zero_action`)."""
    axes = {name: np.linspace(low, high, per_axis) for name, (low, high) in box.ranges.items()}
    points = [
        {name: float(v) for name, v in zip(axes, values, strict=True)} for values in itertools.product(*axes.values())
    ]
    samples = []
    for point in [*points, dict(box.rest), dict(box.goal)]:
        obs, info, physical = box.point(point)
        samples.append(StateSample(obs, info, physical, "grid", point, action=action))
    return samples


def collect_states(
    config: TaskConfig,
    count: int,
    *,
    policies: tuple[str, ...] = ROLLOUT_POLICIES,
    run: Path | None = None,
    seed: int = 0,
) -> list[StateSample]:
    """About `count` states, shared among the policies (and a trained policy's, with `run`), from seeded episodes
    of the config's env."""
    model = load_policy(run / "model.zip") if run is not None else None
    trained = (lambda obs: model.predict(obs, deterministic=True)[0]) if model is not None else None
    return rollout_states(lambda: make_env(config), count, policies=policies, trained=trained, seed=seed)


def rollout_states(
    make: Callable[[], gym.Env],
    count: int,
    *,
    policies: tuple[str, ...] = ROLLOUT_POLICIES,
    trained: Callable[[Any], Any] | None = None,
    seed: int = 0,
) -> list[StateSample]:
    """About `count` states from seeded episodes of `make()`'s env, shared among `policies` ("random", "zero",
    "held") and `trained`, where given."""
    env = make()
    space = env.action_space
    space.seed(seed)
    hold = np.random.default_rng(seed)
    held: dict[str, Any] = {"action": None, "left": 0}

    def held_random(obs: Any) -> Any:
        if held["left"] <= 0:
            held["action"], held["left"] = space.sample(), int(hold.geometric(1.0 / HOLD_STEPS))
        held["left"] -= 1
        return held["action"]

    actors: dict[str, Callable[[Any], Any]] = {
        "random": lambda obs: space.sample(),
        "zero": lambda obs: zero_action(space),
        "held": held_random,
    }
    unknown = set(policies) - set(actors)
    if unknown:
        raise ValueError(f"unknown rollout policies {sorted(unknown)}; known: {', '.join(actors)}")
    chosen = list(policies)
    if trained is not None:
        actors["trained"] = trained
        chosen.append("trained")
    samples: list[StateSample] = []
    per_policy = math.ceil(count / len(chosen))
    episode = 0
    name = getattr(env.spec, "id", "env")
    bar = tqdm(total=per_policy * len(chosen), desc=f"collecting {name} states", unit="state", disable=None)
    try:
        for policy in chosen:
            collected = 0
            while collected < per_policy:
                held["left"] = 0
                for step in episode_steps(env, actors[policy], seed + episode):
                    action = env_action(env, step.action)
                    samples.append(
                        StateSample(step.obs, step.info, step.reward, policy, terminated=step.terminated, action=action)
                    )
                    collected += 1
                    bar.update()
                    if collected >= per_policy:
                        break
                episode += 1
    finally:
        bar.close()
        env.close()
    return samples


def zero_action(space: gym.Space) -> Any:
    """The action that does nothing where there is one: zeros of a Box; a discrete space's first action."""
    if isinstance(space, gym.spaces.Box):
        return np.zeros(space.shape, dtype=space.dtype)
    if isinstance(space, gym.spaces.Discrete):
        return space.start
    return np.asarray(space.start if hasattr(space, "start") else np.zeros(space.shape or ()), dtype=space.dtype)


def policies_in(samples: list[StateSample]) -> list[str]:
    """The rollout policies among the samples, in the order they were collected."""
    return [p for p in dict.fromkeys(s.policy for s in samples) if p != "grid"]
