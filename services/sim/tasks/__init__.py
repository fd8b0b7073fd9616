"""The task registry: every task we ship is a module of this package (`linguafluid.sim.tasks.<name>`, whose `TASK`
is its record: registration, physical metric, state box, panels, frame), and a user's own task is a module named
in `LF_TASK_MODULES` (comma-separated import paths). `TASKS` holds them all, by name; everything that needs to know
a task (the worker, the trainer's env builder and plots, the prompt lab, `linguafluid up --task`) reads it here.

Any other registered Gymnasium id gets a derived record (`task_for`): the env's own reward is its physical metric,
its states are sampled from seeded rollouts, its plot panels are rewards-only, and its frame is `render()` where the
env renders rgb_array."""

from __future__ import annotations

import importlib
import os
import pkgutil
import re
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import yaml
from linguafluid.proto.keys import check_name
from linguafluid.settings import comma_list
from linguafluid.sim import frames
from linguafluid.sim.envs import register_controlgym_envs
from linguafluid.sim.task_record import Registration, SimTask, env_creator

__all__ = [
    "ENV_IDS",
    "SHIPPED",
    "TASKS",
    "Registration",
    "SimTask",
    "derived_task_name",
    "env_creator",
    "get_task",
    "import_modules",
    "parse_make_argument",
    "register_envs",
    "task_for",
]

TASK_MODULES_VARIABLE = "LF_TASK_MODULES"


def _task_of(module_name: str) -> SimTask:
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        raise ValueError(f"cannot import task module {module_name!r}: {error}") from None
    task = getattr(module, "TASK", None)
    if not isinstance(task, SimTask):
        raise ValueError(f"task module {module_name!r} defines no TASK (a linguafluid.sim.task_record.SimTask)")
    return task


def _collect(module_names: Sequence[str]) -> dict[str, SimTask]:
    tasks: dict[str, SimTask] = {}
    for module_name in module_names:
        task = _task_of(module_name)
        check_name("task", task.name)
        if task.name in tasks:
            raise ValueError(f"two task modules declare task {task.name!r} (the second: {module_name})")
        tasks[task.name] = task
    return tasks


def user_task_modules() -> list[str]:
    """The modules named in LF_TASK_MODULES: tasks of the user's own, beside ours."""
    return comma_list(os.environ.get(TASK_MODULES_VARIABLE))


# ours: every module of this package (a new task is a new module here, and nothing else)
SHIPPED: dict[str, SimTask] = _collect(
    sorted(f"{__name__}.{module.name}" for module in pkgutil.iter_modules(__path__) if not module.name.startswith("_"))
)
TASKS: dict[str, SimTask] = {**SHIPPED}
for _name, _task in _collect(user_task_modules()).items():
    if _name in TASKS:
        raise ValueError(f"{TASK_MODULES_VARIABLE}: task {_name!r} is one of ours already")
    TASKS[_name] = _task
# every Gymnasium id a task registers, with its registration
ENV_IDS: dict[str, Registration] = {
    env_id: registration for task in TASKS.values() for env_id, registration in task.registrations.items()
}


def register_envs() -> None:
    """Register every task's Gymnasium ids and controlgym's PDE suite (idempotent; entry points only)."""
    for task in TASKS.values():
        task.register()
    register_controlgym_envs()


register_envs()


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
    ours = [known for known in TASKS.values() if env_id in known.versions]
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
        imports=tuple(imports),
        derived=True,
    )
