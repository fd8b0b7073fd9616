"""Task configs (`configs/<task>.yaml`): goal, template, env settings, PPO hyperparameters. Validated on load."""

from __future__ import annotations

from collections.abc import Callable
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import yaml
from linguafluid.spec import RewardSpec, TemplateError, TemplateSpec, TransformSpec, WeightedSpec
from linguafluid.spec.weighted import weighted_from_config
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

if TYPE_CHECKING:
    from linguafluid.sim.tasks import SimTask


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class EnvConfig(_Strict):
    id: str  # one of our tasks' env versions, or any registered Gymnasium id
    imports: list[str] = Field(default_factory=list)  # modules imported first, for the ids they register
    n_envs: int = Field(default=1, ge=1)
    kwargs: dict[str, Any] = Field(default_factory=dict)
    # The policy acts in [-1, 1]^n, mapped affinely onto the env's action box (the env keeps physical units).
    rescale_actions: bool = False
    # Train on exactly these workers ("name", or "name@<zenoh session id>" to pin the session that must answer for
    # it), instead of every live worker of the task: where other hosts may declare workers of the same task.
    workers: list[str] = Field(default_factory=list)


class NetArch(_Strict):
    pi: list[int]
    vf: list[int]


Schedule = float | Annotated[str, Field(pattern=r"^lin_[0-9.eE+-]+$")]  # RL-Zoo's "lin_0.001": linear to 0


class PPOConfig(_Strict):
    """The paper's PPO: Adam, lr 3e-4, gamma 0.99, GAE 0.95, clip 0.2, 2 x 64 MLPs, 10 epochs, minibatch 64,
    2048 steps per rollout, entropy 0.01, value coefficient 0.5, max grad norm 0.5. RL-Zoo's settings where it tunes
    the id (`linguafluid.trainer.zoo`): its linear schedules, policy arguments and `normalize`."""

    learning_rate: Schedule = 3e-4
    n_steps: int = Field(default=2048, ge=1)
    batch_size: int = Field(default=64, ge=1)
    n_epochs: int = Field(default=10, ge=1)
    gamma: float = Field(default=0.99, gt=0, le=1)
    gae_lambda: float = Field(default=0.95, ge=0, le=1)
    clip_range: Schedule = 0.2
    ent_coef: float = 0.01
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    net_arch: list[int] | NetArch = Field(default_factory=lambda: [64, 64])  # one list: the same for pi and vf
    activation_fn: Literal["tanh", "relu"] = "tanh"
    ortho_init: bool = True
    # The Gaussian policy's starting log standard deviation (SB3's default 0: std 1, the whole of a [-1, 1] box).
    log_std_init: float = Field(default=0.0, ge=-5.0, le=1.0)
    # Exploration: SB3's default draws the action noise afresh each step. `use_sde` (gSDE) instead draws a noise
    # matrix every `sde_sample_freq` steps (-1: once per rollout) and applies it to the policy's last features, so
    # the noise stays correlated over time, which a wake that answers to the action held over tens of steps can
    # feel. Under gSDE, log_std_init scales that matrix: the action's std is its product with the features.
    use_sde: bool = False
    sde_sample_freq: int = Field(default=-1, ge=-1)
    # RL-Zoo's `normalize: true`: SB3's VecNormalize of the observations, and of the rewards where the run trains on
    # the physical reward (a semantic reward is a cosine of unit scale already, scored after the step); its
    # statistics are saved beside model.zip (vecnormalize.pkl) and applied wherever the policy acts.
    normalize: bool = False

    def sb3_kwargs(self) -> dict[str, Any]:
        from torch import nn

        kwargs = self.model_dump(exclude={"net_arch", "log_std_init", "activation_fn", "ortho_init", "normalize"})
        kwargs["learning_rate"] = schedule(self.learning_rate)
        kwargs["clip_range"] = schedule(self.clip_range)
        arch = self.net_arch if isinstance(self.net_arch, NetArch) else NetArch(pi=self.net_arch, vf=self.net_arch)
        kwargs["policy_kwargs"] = {
            "net_arch": arch.model_dump(),
            "log_std_init": self.log_std_init,
            "activation_fn": {"tanh": nn.Tanh, "relu": nn.ReLU}[self.activation_fn],
            "ortho_init": self.ortho_init,
        }
        return kwargs


def schedule(value: float | str) -> float | Callable[[float], float]:
    """A constant, or RL-Zoo's `lin_X`: X times the remaining progress (1 at the start, 0 at the end), as SB3 takes."""
    if isinstance(value, float | int):
        return float(value)
    start = float(value.removeprefix("lin_"))
    return LinearSchedule(start)


class LinearSchedule:
    """X * progress_remaining (a class, not a lambda: SB3 saves it with the model)."""

    def __init__(self, start: float) -> None:
        self.start = start

    def __call__(self, progress_remaining: float) -> float:
        return progress_remaining * self.start


class EmbedderClientConfig(_Strict):
    url: str = "http://127.0.0.1:8100"
    model: str | None = None  # None: the service's default model
    timeout_s: float = Field(default=30.0, gt=0)
    retry_for_s: float = Field(default=60.0, ge=0)


class RewardPart(_Strict):
    """One part of a weighted reward (`reward_parts:`): its weight, and a spec's reward part of its own."""

    weight: float = Field(allow_inf_nan=False)
    goal: str | None = Field(default=None, min_length=1, description="default: the config's goal")
    template: TemplateSpec
    reward_transform: TransformSpec = Field(default_factory=TransformSpec)


class TaskConfig(_Strict):
    model_config = ConfigDict(extra="forbid", ignored_types=(cached_property,))

    task: str = Field(
        default="", description="a task of the registry (linguafluid.sim.tasks) or a name; default: derived from env.id"
    )
    # the reward spec's part: both, or neither for a config that trains only on the physical reward
    goal: str | None = Field(default=None, min_length=1)
    template: TemplateSpec | None = None
    env: EnvConfig
    ppo: PPOConfig = Field(default_factory=PPOConfig)
    timesteps: int = Field(default=1_000_000, ge=1)
    embedder: EmbedderClientConfig = Field(default_factory=EmbedderClientConfig)
    eval_episodes: int = Field(default=100, ge=1)
    reward_transform: TransformSpec = Field(default_factory=TransformSpec)
    # instead of template and reward_transform: a weighted sum of rewards, each with its own template and transform
    # (`linguafluid.spec.weighted`); `goal` is each part's where the part names none
    reward_parts: list[RewardPart] | None = Field(default=None, min_length=2)
    # what the results table calls this reward; default: the shipped config it matches (compare.reward_label)
    label: str | None = Field(default=None, min_length=1, max_length=80)

    @model_validator(mode="after")
    def _env_is_a_version_of_the_tasks(self) -> TaskConfig:
        """env.id is a version of the named task's env (one its workers can serve), or a registered Gymnasium id
        whose task is derived from it: the task's name is then filled in where the config gives none."""
        self.task = self.sim_task.name  # a ValueError names what is unknown and what is known
        return self

    @model_validator(mode="after")
    def _goal_and_template_go_together(self) -> TaskConfig:
        if self.reward_parts is not None:
            if self.template is not None:
                raise ValueError("reward_parts replaces template and reward_transform: give one or the other")
            if self.goal is None and any(part.goal is None for part in self.reward_parts):
                raise ValueError("reward_parts: a part without a goal takes the config's goal, and there is none")
            try:
                self.reward_spec()
            except ValidationError as error:  # the weighted spec's own checks: a spec twice, a weight of 0
                raise ValueError(f"reward_parts: {_message(error.errors()[0])}") from None
        elif (self.goal is None) != (self.template is None):
            raise ValueError("goal and template go together: both (a semantic reward), or neither (physical only)")
        return self

    @property
    def has_reward_spec(self) -> bool:
        return self.goal is not None or self.reward_parts is not None

    @property
    def templates(self) -> list[TemplateSpec]:
        """Every template that writes this config's sentences: the one, or each part's."""
        if self.reward_parts is not None:
            return [part.template for part in self.reward_parts]
        return [self.template] if self.template is not None else []

    @cached_property
    def sim_task(self) -> SimTask:
        """The registry's record of this config's task (`linguafluid.sim.tasks.task_for`)."""
        from linguafluid.sim.tasks import task_for

        return task_for(self.task or None, self.env.id, self.env.imports)

    @model_validator(mode="after")
    def _template_describes_the_tasks_states(self) -> TaskConfig:
        """Describe the task's rest state once, so a quantity that is not a scalar (`obs`) or overflows fails on
        load, not mid-training. Info keys the state box does not model read as 1.0 here."""
        box = self.sim_task.state_box
        if box is None:
            return self
        for spec in self.templates:
            template = spec.build()
            # a box's point has no action: a template that reads one is checked on its first step instead
            if not template.reads_action:
                obs, info, _ = box.point(box.rest)
                try:
                    template.describe(obs, _AnyInfo(info))
                except TemplateError as error:
                    raise ValueError(f"template: {error}") from None
        return self

    def reward_spec(self) -> RewardSpec | WeightedSpec:
        """The config's reward part as the spec the embedder serves and `linguafluid.client` takes: a weighted one
        where the config has `reward_parts`."""
        if self.reward_parts is not None:  # the parts' defaults (the config's goal and model) live in one place
            return weighted_from_config(
                self.model_dump(mode="json", include={"goal", "reward_parts", "embedder"}, exclude_none=True)
            )
        if self.goal is None or self.template is None:
            raise ConfigError(
                f"the {self.task} config has no semantic reward (goal and template): train it with --reward physical"
            )
        return RewardSpec(
            goal=self.goal, template=self.template, transform=self.reward_transform, model=self.embedder.model
        )


class _AnyInfo(dict):
    def __missing__(self, key: str) -> float:
        return 1.0


class ConfigError(ValueError):
    pass


def load_config(path: str | Path) -> TaskConfig:
    path = Path(path)
    try:
        raw = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ConfigError(f"config {path} does not exist") from None
    except yaml.YAMLError as error:
        raise ConfigError(f"config {path} is not valid YAML: {error}") from None
    if not isinstance(raw, dict):
        raise ConfigError(f"config {path} must be a mapping")
    try:
        return TaskConfig.model_validate(raw)
    except ValidationError as error:
        problems = "; ".join(
            f"{'.'.join(str(p) for p in item['loc']) or 'config'}: {_message(item)}" for item in error.errors()
        )
        raise ConfigError(f"config {path}: {problems}") from None


def config_of_spec(
    env_id: str,
    spec: RewardSpec | WeightedSpec | None,
    *,
    imports: list[str] | None = None,
    env_kwargs: dict[str, Any] | None = None,
    label: str | None = None,
) -> dict[str, Any]:
    """A config, as the mapping a YAML file holds, from an env id and a reward spec: the spec as the reward, PPO's
    settings and budget from RL-Zoo where it has the id, else the paper's (`linguafluid.trainer.zoo`)."""
    from linguafluid.trainer.zoo import zoo_ppo

    ppo, n_envs, timesteps = zoo_ppo(env_id)
    env: dict[str, Any] = {"id": env_id, "n_envs": n_envs}
    if imports:
        env["imports"] = list(imports)
    if env_kwargs:
        env["kwargs"] = dict(env_kwargs)
    raw: dict[str, Any] = {"label": label} if label else {}
    if isinstance(spec, WeightedSpec):
        raw["reward_parts"] = [
            {
                "weight": part.weight,
                "goal": part.spec.goal,
                "template": part.spec.template.model_dump(),
                "reward_transform": part.spec.transform.model_dump(exclude_none=True),
            }
            for part in spec.parts
        ]
    elif spec is not None:
        raw.update(
            goal=spec.goal,
            template=spec.template.model_dump(),
            reward_transform=spec.transform.model_dump(exclude_none=True),
        )
    if spec is not None and spec.model:
        raw["embedder"] = {"model": spec.model}
    return {**raw, "env": env, "ppo": ppo, "timesteps": timesteps}


def config_for_env(
    env_id: str, spec: RewardSpec | WeightedSpec | None, imports: list[str] | None = None, label: str | None = None
) -> TaskConfig:
    """`train --env-id ID [--spec SPEC]`: the config of `config_of_spec`, validated (without a spec, of the env
    alone: for `--reward physical`)."""
    try:
        return TaskConfig.model_validate(config_of_spec(env_id, spec, imports=imports, label=label))
    except ValidationError as error:
        raise ConfigError(f"--env-id {env_id}: {_message(error.errors()[0])}") from None


def _message(problem: Any) -> str:
    """pydantic's message of a validation problem, without its "Value error, " prefix."""
    return str(problem["msg"]).removeprefix("Value error, ")
