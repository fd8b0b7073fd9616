"""What a task is: one `SimTask` record (env id, physical metric, the ids it registers, state box, panels, frame,
worker envs), and how it makes its envs. Each task we ship declares its record in a module of its own,
`linguafluid.sim.tasks.<name>`; the registry there (`linguafluid.sim.tasks`) collects them, and derives a record
for any other registered Gymnasium id (`task_for`)."""

from __future__ import annotations

import dataclasses
import functools
import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, NamedTuple

import gymnasium as gym
from gymnasium.envs.registration import register, registry
from gymnasium.vector import AutoresetMode
from linguafluid.sim import frames
from linguafluid.sim.envs.vector import SequentialVectorEnv
from linguafluid.sim.state_boxes import StateBox

if TYPE_CHECKING:  # matplotlib is imported only where a plot is drawn, never by a worker
    from linguafluid.sim.panels import Panels
    from linguafluid.sim.trace import RolloutTrace


class Registration(NamedTuple):
    """One Gymnasium id a task registers: its env and batched vector env ("module:attr", imported when an env is
    made; without one, `make_vec` steps single envs one after another), the make arguments of this version, and
    its episode length (Gymnasium's TimeLimit)."""

    entry_point: str
    vector_entry_point: str | None = None
    kwargs: Mapping[str, object] | None = None
    max_episode_steps: int | None = None


@dataclass(frozen=True)
class SimTask:
    name: str
    env_id: str
    # key of the physical metric in the env's info; "reward" means the env's own reward is the metric
    physical_metric: str
    make_kwargs: dict[str, Any] = field(default_factory=dict)
    # the Gymnasium ids this task registers (env_id among them, where it is not Gymnasium's own); the others are
    # versions a config or a worker may name instead of env_id
    registrations: Mapping[str, Registration] = field(default_factory=dict)
    state_box: StateBox | None = None  # the prompt lab's sampler, rest state and goal
    # its evaluation plot's panels: what the state and the policy did, over the empty reward axis it returns
    # (None: the reward panel alone)
    rollout_panels: Callable[[RolloutTrace], Panels] | None = None
    frame: Callable[[gym.Env], Any] = frames.field  # the dashboard's live picture of an env (RGB array)
    worker_envs: int = 1  # envs per worker by default (the worker's `--envs`)
    # the batched vector env of env_id where its registration names none (Gymnasium's own ids): (num_envs, *,
    # autoreset_mode, **make_kwargs) -> VectorEnv
    vector_env: Callable[..., gym.vector.VectorEnv] | None = None
    # compute backends its env takes as a `backend` make argument (the worker's --backend), first the default
    backends: tuple[str, ...] = ()
    # modules imported before the env is made (their registration side effects), for a derived task
    imports: tuple[str, ...] = ()
    derived: bool = False  # not one of ours: a record made from a Gymnasium id by `task_for`

    @property
    def versions(self) -> tuple[str, ...]:
        """Every env id this task runs: env_id first, then the other versions it registers."""
        return (self.env_id, *(env_id for env_id in self.registrations if env_id != self.env_id))

    def register(self) -> None:
        """Register this task's ids with Gymnasium (idempotent); entry points only, no env module is imported."""
        for env_id, entry in self.registrations.items():
            if env_id not in registry:
                register(
                    id=env_id,
                    entry_point=entry.entry_point,
                    vector_entry_point=entry.vector_entry_point,
                    kwargs=dict(entry.kwargs or {}),
                    max_episode_steps=entry.max_episode_steps,
                )

    def check_env_id(self, env_id: str | None) -> str:
        """env_id if it is a version of this task's env (None: the task's default)."""
        if env_id is None:
            return self.env_id
        if env_id not in self.versions:
            known = ", ".join(self.versions)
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
