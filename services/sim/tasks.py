"""The task registry: one record per task, read by everything else that needs to know a task (the worker, the
trainer's env builder and plots, the prompt lab, `linguafluid up --task`); tests/test_registry.py checks that the
configs and docker-compose.yml agree with it.

Our three tasks are records in `TASKS`. Any other registered Gymnasium id gets a derived record (`task_for`): the
env's own reward is its physical metric, its states are sampled from seeded rollouts, its plot panels are
rewards-only, and its frame is `render()` where the env renders rgb_array."""

from __future__ import annotations

import dataclasses
import functools
import importlib
import inspect
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import linguafluid.sim.envs  # noqa: F401  (registers LinguaFluid ids)
import yaml
from gymnasium.vector import AutoresetMode
from linguafluid.proto.keys import check_name
from linguafluid.sim import frames, state_boxes
from linguafluid.sim.envs.pendulum import pendulum_vector_env
from linguafluid.sim.envs.vector import SequentialVectorEnv
from linguafluid.sim.state_boxes import StateBox


@dataclass(frozen=True)
class SimTask:
    name: str
    env_id: str
    # key of the physical metric in the env's info; "reward" means the env's own reward is the metric
    physical_metric: str
    make_kwargs: dict[str, Any] = field(default_factory=dict)
    state_box: StateBox | None = None  # the prompt lab's sampler, rest state and goal
    # its evaluation plot's panels: a function of `linguafluid.sim.panels`, by name (matplotlib is imported only
    # where a plot is drawn, never by a worker)
    rollout_panels: str = "rewards_only"
    frame: Callable[[gym.Env], Any] = frames.field  # the dashboard's live picture of an env (RGB array)
    worker_envs: int = 1  # envs per worker by default (docker-compose.yml's `--envs`)
    compose_profile: str | None = None  # the docker-compose.yml profile of its worker (None: always started)
    # other registered versions of the task's env that a config or a worker may name instead of env_id
    other_versions: tuple[str, ...] = ()
    # the batched vector env of env_id where its registration names none (Gymnasium's own ids): (num_envs, *,
    # autoreset_mode, **make_kwargs) -> VectorEnv
    vector_env: Callable[..., gym.vector.VectorEnv] | None = None
    # compute backends its env takes as a `backend` make argument (the worker's --backend), first the default
    backends: tuple[str, ...] = ()
    # modules imported before the env is made (their registration side effects), for a derived task
    imports: tuple[str, ...] = ()
    derived: bool = False  # not one of ours: a record made from a Gymnasium id by `task_for`

    @property
    def compose_service(self) -> str:
        return f"sim-{self.name}"

    def check_env_id(self, env_id: str | None) -> str:
        """env_id if it is a version of this task's env (None: the task's default)."""
        if env_id is None:
            return self.env_id
        if env_id not in (self.env_id, *self.other_versions):
            known = ", ".join((self.env_id, *self.other_versions))
            raise ValueError(f"task {self.name!r} runs {known}, not {env_id!r}")
        return env_id

    def make(self, *, env_id: str | None = None, **overrides: Any) -> gym.Env:
        """One env, as `gymnasium.make` builds it (its registration's TimeLimit included)."""
        return gym.make(self._registration(self.check_env_id(env_id)), **{**self.make_kwargs, **overrides})

    def _registration(self, env_id: str) -> str | gym.envs.registration.EnvSpec:
        """What `gym.make` is given: the id, or for a derived task whose env's `reset` takes no `options` (which
        every Gymnasium wrapper passes) its spec with the env wrapped to drop them."""
        if not self.derived:
            return env_id
        spec = gym.spec(env_id)
        creator = env_creator(spec)
        reset = getattr(creator, "reset", None) if inspect.isclass(creator) else None
        if reset is not None and _takes_options(reset):
            return env_id
        return dataclasses.replace(spec, entry_point=functools.partial(_made_taking_options, creator))

    def make_vec(self, num_envs: int, *, env_id: str | None = None, **overrides: Any) -> gym.vector.VectorEnv:
        """num_envs envs in Gymnasium's SAME_STEP autoreset (SB3's convention): on the id's batched solver where
        it registers one (`vector_entry_point`) or the task names one (`vector_env`), else SequentialVectorEnv over
        gym.make (what SyncVectorEnv gives). The one factory of the task's envs for training: its workers and
        `train --local` both step what it builds."""
        env_id = self.check_env_id(env_id)
        kwargs = {**self.make_kwargs, **overrides}
        if self.vector_env is not None and env_id == self.env_id:
            return self.vector_env(num_envs, autoreset_mode=AutoresetMode.SAME_STEP, **kwargs)
        # a derived task's envs are exactly what gym.make gives, wrappers included, whatever its id registers beside
        if not self.derived and gym.spec(env_id).vector_entry_point is not None:
            return gym.make_vec(
                env_id,
                num_envs=num_envs,
                vectorization_mode="vector_entry_point",
                autoreset_mode=AutoresetMode.SAME_STEP,
                **kwargs,
            )
        registration = self._registration(env_id)
        return SequentialVectorEnv(
            [lambda: gym.make(registration, **kwargs) for _ in range(num_envs)], autoreset_mode=AutoresetMode.SAME_STEP
        )

    def frame_kwargs(self, env_id: str) -> dict[str, Any]:
        """The make arguments that let a derived task's env draw its frame (`render_mode="rgb_array"`, where its
        class lists that mode); ours draw without any."""
        if not self.derived:
            return {}
        modes = getattr(env_creator(gym.spec(env_id)), "metadata", {}).get("render_modes", ())
        return {"render_mode": "rgb_array"} if "rgb_array" in modes else {}

    def metric(self, reward: float, info: dict[str, Any]) -> float:
        return float(reward if self.physical_metric == "reward" else info[self.physical_metric])


def env_creator(spec: gym.envs.registration.EnvSpec) -> Callable[..., Any]:
    """The class or function a registration makes its env with: Gymnasium takes a "module:attr" string or the
    callable itself as `entry_point`."""
    entry = spec.entry_point
    if entry is None:
        raise ValueError(f"{spec.id} is registered without an entry point")
    return entry if callable(entry) else gym.envs.registration.load_env_creator(entry)


def _takes_options(reset: Callable[..., Any]) -> bool:
    parameters = inspect.signature(reset).parameters.values()
    return any(p.name == "options" or p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters)


class _ResetWithoutOptions(gym.Wrapper):
    """An env whose `reset` takes no `options` (controlgym 1.0's, a user's older env), as Gymnasium's wrappers call
    it: options are dropped (an env that cannot take them has no use for them), the seed is passed on."""

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        return self.env.reset(seed=seed)


def _made_taking_options(creator: Callable[..., gym.Env], **kwargs: Any) -> gym.Env:
    env = creator(**kwargs)
    return env if _takes_options(env.reset) else _ResetWithoutOptions(env)


GYM_PROFILE = "gym"  # the docker-compose.yml profile of the generic worker (`sim-gym`, any Gymnasium id)

TASKS: dict[str, SimTask] = {
    task.name: task
    for task in (
        SimTask(
            "pendulum",
            "Pendulum-v1",
            physical_metric="reward",
            state_box=state_boxes.PENDULUM,
            rollout_panels="pendulum",
            frame=frames.pendulum,
            vector_env=pendulum_vector_env,
        ),
        SimTask(
            "burgers",
            "LinguaFluid/Burgers-v0",
            physical_metric="observation_l2",
            state_box=state_boxes.BURGERS,
            rollout_panels="burgers",
            worker_envs=4,
            compose_profile="burgers",
        ),
        SimTask(
            "cylinder",
            "LinguaFluid/CylinderWake-v1",
            physical_metric="C_P",
            state_box=state_boxes.CYLINDER,
            rollout_panels="cylinder",
            worker_envs=2,  # one per core, one solver call per step (CylinderWakeVectorEnv)
            backends=("numba", "cuda"),
            other_versions=("LinguaFluid/CylinderWake-v0", "LinguaFluid/CylinderWake-v2"),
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


def import_modules(modules: Sequence[str]) -> None:
    """Import each module for its side effects (a package that registers Gymnasium ids); a ValueError names one
    that cannot be imported."""
    for module in modules:
        try:
            importlib.import_module(module)
        except ImportError as error:
            raise ValueError(f"cannot import module {module!r} (env imports): {error}") from None


def derived_task_name(env_id: str) -> str:
    """A Gymnasium id as a task name, one Zenoh key chunk: CartPole-v1 stays, ALE/Pong-v5 becomes ALE.Pong-v5."""
    return re.sub(r"[^A-Za-z0-9_.-]", "_", env_id.replace("/", "."))


def _versions(task: SimTask) -> tuple[str, ...]:
    return (task.env_id, *task.other_versions)


def task_for(task: str | None = None, env_id: str | None = None, imports: Sequence[str] = ()) -> SimTask:
    """The record that runs `env_id` (under the name `task`, where given): one of ours by name or by any of its env
    versions, else one derived from the Gymnasium registration of `env_id`, after importing `imports`. A ValueError
    of one line names what is unknown and what is known."""
    if task is not None and task in TASKS:
        TASKS[task].check_env_id(env_id)
        return TASKS[task]
    if env_id is None:
        raise ValueError(
            f"unknown task {task!r}; known: {', '.join(TASKS)}, or any registered Gymnasium id (--env-id ID)"
        )
    import_modules(imports)
    ours = [known for known in TASKS.values() if env_id in _versions(known)]
    if ours and task is None:
        return ours[0]
    try:
        registered = gym.spec(env_id)
    except gym.error.Error as error:
        raise ValueError(
            f"unknown env id {env_id!r}: {error} Known tasks: {', '.join(TASKS)}; any id Gymnasium registers works "
            f"(add the module that registers it to env.imports / --import)"
        ) from None
    name = check_name("task", task) if task is not None else derived_task_name(registered.id)
    return SimTask(
        name,
        registered.id,
        physical_metric="reward",
        frame=frames.rendered,
        compose_profile=GYM_PROFILE,
        imports=tuple(imports),
        derived=True,
    )
