"""Task configs (`configs/<task>.yaml`): goal, template, env settings, PPO hyperparameters. Validated on load."""

from __future__ import annotations

from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml
from linguafluid.spec import RewardSpec, TemplateError, TemplateSpec, TransformSpec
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


class PPOConfig(_Strict):
    """The paper's PPO: Adam, lr 3e-4, gamma 0.99, GAE 0.95, clip 0.2, 2 x 64 MLPs, 10 epochs, minibatch 64,
    2048 steps per rollout, entropy 0.01, value coefficient 0.5, max grad norm 0.5."""

    learning_rate: float = 3e-4
    n_steps: int = Field(default=2048, ge=1)
    batch_size: int = Field(default=64, ge=1)
    n_epochs: int = Field(default=10, ge=1)
    gamma: float = Field(default=0.99, gt=0, le=1)
    gae_lambda: float = Field(default=0.95, ge=0, le=1)
    clip_range: float = Field(default=0.2, gt=0)
    ent_coef: float = 0.01
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    net_arch: list[int] = Field(default_factory=lambda: [64, 64])
    # The Gaussian policy's starting log standard deviation (SB3's default 0: std 1, the whole of a [-1, 1] box).
    log_std_init: float = Field(default=0.0, ge=-5.0, le=1.0)
    # Exploration: SB3's default draws the action noise afresh each step. `use_sde` (gSDE) instead draws a noise
    # matrix every `sde_sample_freq` steps (-1: once per rollout) and applies it to the policy's last features, so
    # the noise stays correlated over time, which a wake that answers to the action held over tens of steps can
    # feel. Under gSDE, log_std_init scales that matrix: the action's std is its product with the features.
    use_sde: bool = False
    sde_sample_freq: int = Field(default=-1, ge=-1)

    def sb3_kwargs(self) -> dict[str, Any]:
        kwargs = self.model_dump(exclude={"net_arch", "log_std_init"})
        kwargs["policy_kwargs"] = {
            "net_arch": {"pi": list(self.net_arch), "vf": list(self.net_arch)},
            "log_std_init": self.log_std_init,
        }
        return kwargs


class EmbedderClientConfig(_Strict):
    url: str = "http://127.0.0.1:8100"
    model: str | None = None  # None: the service's default model
    timeout_s: float = Field(default=30.0, gt=0)
    retry_for_s: float = Field(default=60.0, ge=0)


class TaskConfig(_Strict):
    model_config = ConfigDict(extra="forbid", ignored_types=(cached_property,))

    task: str = Field(default="", description="pendulum, burgers, cylinder, or a name; default: derived from env.id")
    goal: str = Field(min_length=1)
    template: TemplateSpec
    env: EnvConfig
    ppo: PPOConfig = Field(default_factory=PPOConfig)
    timesteps: int = Field(default=1_000_000, ge=1)
    embedder: EmbedderClientConfig = Field(default_factory=EmbedderClientConfig)
    eval_episodes: int = Field(default=100, ge=1)
    reward_transform: TransformSpec = Field(default_factory=TransformSpec)
    # what the results table calls this reward; default: the shipped config it matches (compare.reward_label)
    label: str | None = Field(default=None, min_length=1, max_length=80)

    @model_validator(mode="after")
    def _env_is_a_version_of_the_tasks(self) -> TaskConfig:
        """env.id is a version of the named task's env (one its workers can serve), or a registered Gymnasium id
        whose task is derived from it: the task's name is then filled in where the config gives none."""
        self.task = self.sim_task.name  # a ValueError names what is unknown and what is known
        return self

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
        if box is not None:
            obs, info, _ = box.point(box.rest)
            try:
                self.template.build().describe(obs, _AnyInfo(info))
            except TemplateError as error:
                raise ValueError(f"template: {error}") from None
        return self

    def reward_spec(self) -> RewardSpec:
        """The config's reward part as the spec the embedder serves and `linguafluid.client` takes."""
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
    spec: RewardSpec,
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
    raw: dict[str, Any] = {
        **({"label": label} if label else {}),
        "goal": spec.goal,
        "template": spec.template.model_dump(),
        "reward_transform": spec.transform.model_dump(exclude_none=True),
        "env": env,
        "ppo": ppo,
        "timesteps": timesteps,
    }
    if spec.model:
        raw["embedder"] = {"model": spec.model}
    return raw


def config_for_env(env_id: str, spec: RewardSpec, imports: list[str] | None = None) -> TaskConfig:
    """`train --env-id ID --spec SPEC`: the config of `config_of_spec`, validated."""
    try:
        return TaskConfig.model_validate(config_of_spec(env_id, spec, imports=imports))
    except ValidationError as error:
        raise ConfigError(f"--env-id {env_id} --spec: {_message(error.errors()[0])}") from None


def _message(problem: Any) -> str:
    """pydantic's message of a validation problem, without its "Value error, " prefix."""
    return str(problem["msg"]).removeprefix("Value error, ")
