"""The tasks a sim worker can host: Gymnasium id and the name of the task's physical metric."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import linguafluid.sim.envs  # noqa: F401  (registers LinguaFluid ids)
import yaml
from linguafluid.sim import state_boxes
from linguafluid.sim.state_boxes import StateBox


@dataclass(frozen=True)
class SimTask:
    name: str
    env_id: str
    # key of the physical metric in the env's info; "reward" means the env's own reward is the metric
    physical_metric: str
    make_kwargs: dict[str, Any] = field(default_factory=dict)
    # Hand workers the bare env: its own contract is exact (truncation included), and a bare env can take the
    # batched `step_many` path. Wrapped envs (Gymnasium's TimeLimit on Pendulum) keep their wrappers.
    unwrap: bool = False
    state_box: StateBox | None = None  # the prompt lab's sampler, rest state and goal

    def make(self, **overrides: Any) -> gym.Env:
        env = gym.make(self.env_id, **{**self.make_kwargs, **overrides})
        return env.unwrapped if self.unwrap else env

    def metric(self, reward: float, info: dict[str, Any]) -> float:
        return float(reward if self.physical_metric == "reward" else info[self.physical_metric])


TASKS: dict[str, SimTask] = {
    task.name: task
    for task in (
        SimTask("pendulum", "Pendulum-v1", physical_metric="reward", state_box=state_boxes.PENDULUM),
        SimTask(
            "burgers",
            "LinguaFluid/Burgers-v0",
            physical_metric="observation_l2",
            unwrap=True,
            state_box=state_boxes.BURGERS,
        ),
        SimTask(
            "cylinder",
            "LinguaFluid/CylinderWake-v1",
            physical_metric="C_P",
            unwrap=True,
            state_box=state_boxes.CYLINDER,
        ),
    )
}


def parse_make_argument(text: str) -> tuple[str, Any]:
    """`KEY=VALUE` with VALUE read as YAML (6 -> int, 6.5 -> float, true -> bool, else a string): one env make
    argument, as the worker's and the trainer's `--env` flags take it."""
    key, sep, value = text.partition("=")
    if not sep or not key.isidentifier():
        raise ValueError(f"--env takes KEY=VALUE (e.g. xi0=6), got {text!r}")
    return key, yaml.safe_load(value)


def get_task(name: str) -> SimTask:
    try:
        return TASKS[name]
    except KeyError:
        raise ValueError(f"unknown task {name!r}; known: {', '.join(TASKS)}") from None
