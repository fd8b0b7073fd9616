"""The task registry: one record per task, read by everything else that needs to know a task (the worker, the
trainer's env builder and plots, the prompt lab, `linguafluid up --task`); tests/test_registry.py checks that the
configs and docker-compose.yml agree with it."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import linguafluid.sim.envs  # noqa: F401  (registers LinguaFluid ids)
import yaml
from linguafluid.sim import frames, panels, state_boxes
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
    rollout_panels: Callable[[dict[str, Any]], panels.Panels] = panels.rewards_only  # evaluation plot
    frame: Callable[[gym.Env], Any] = frames.field  # the dashboard's live picture of an env (RGB array)
    worker_envs: int = 1  # envs per worker by default (docker-compose.yml's `--envs`)
    compose_profile: str | None = None  # the docker-compose.yml profile of its worker (None: always started)

    @property
    def compose_service(self) -> str:
        return f"sim-{self.name}"

    def make(self, **overrides: Any) -> gym.Env:
        env = gym.make(self.env_id, **{**self.make_kwargs, **overrides})
        return env.unwrapped if self.unwrap else env

    def metric(self, reward: float, info: dict[str, Any]) -> float:
        return float(reward if self.physical_metric == "reward" else info[self.physical_metric])


TASKS: dict[str, SimTask] = {
    task.name: task
    for task in (
        SimTask(
            "pendulum",
            "Pendulum-v1",
            physical_metric="reward",
            state_box=state_boxes.PENDULUM,
            rollout_panels=panels.pendulum,
            frame=frames.pendulum,
        ),
        SimTask(
            "burgers",
            "LinguaFluid/Burgers-v0",
            physical_metric="observation_l2",
            unwrap=True,
            state_box=state_boxes.BURGERS,
            rollout_panels=panels.burgers,
            worker_envs=4,
            compose_profile="burgers",
        ),
        SimTask(
            "cylinder",
            "LinguaFluid/CylinderWake-v1",
            physical_metric="C_P",
            unwrap=True,
            state_box=state_boxes.CYLINDER,
            rollout_panels=panels.cylinder,
            worker_envs=2,  # one per core, stepped together (CylinderWakeEnv.step_many)
            compose_profile="cylinder",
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
