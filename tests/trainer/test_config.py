"""Task configs load and validate with clear errors."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import pytest
from linguafluid.trainer.config import ConfigError, load_config
from stable_baselines3 import PPO
from stable_baselines3.common.distributions import StateDependentNoiseDistribution

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = sorted((ROOT / "configs").glob("*.yaml")) + sorted((ROOT / "configs" / "paper").glob("*.yaml"))
PENDULUM = ROOT / "configs" / "pendulum.yaml"


PAPER_PPO = {"learning_rate": 3e-4, "gamma": 0.99, "gae_lambda": 0.95, "clip_range": 0.2, "n_steps": 2048,
             "batch_size": 64, "n_epochs": 10, "net_arch": [64, 64], "ent_coef": 0.01, "vf_coef": 0.5,
             "max_grad_norm": 0.5}  # fmt: skip
# Where a task departs from it, on purpose and said so in its configs: the cylinder's 30-step episodes want shorter
# rollouts (more updates within the affordable 6e4 steps) and no entropy bonus.
DEPARTURES = {"cylinder": ({"n_steps": 512, "ent_coef": 0.0}, 60_000)}


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_shipped_configs_load_with_the_papers_ppo_or_a_stated_departure(path: Path) -> None:
    config = load_config(path)
    assert config.task == path.stem and config.goal
    changes, timesteps = DEPARTURES.get(config.task, ({}, 1_000_000))
    assert {key: getattr(config.ppo, key) for key in PAPER_PPO} == {**PAPER_PPO, **changes}
    assert config.timesteps == timesteps


def test_errors_name_the_problem(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(PENDULUM.read_text().replace("batch_size: 64", "batch_sise: 64"))
    with pytest.raises(ConfigError, match=r"ppo\.batch_sise"):
        load_config(bad)
    bad.write_text(PENDULUM.read_text().replace("obs[2]", "obs[2"))
    with pytest.raises(ConfigError, match="cannot parse"):
        load_config(bad)
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "missing.yaml")
    bad.write_text("- just\n- a list\n")
    with pytest.raises(ConfigError, match="mapping"):
        load_config(bad)


@pytest.mark.parametrize(
    ("quantity", "problem"),
    [("obs", "not a scalar"), ("10.0**400", "OverflowError"), ("9**9**9", "OverflowError"), ("obs[7]", "IndexError")],
)
def test_quantities_that_cannot_describe_a_state_fail_on_load(tmp_path: Path, quantity: str, problem: str) -> None:
    bad = tmp_path / "bad.yaml"
    paper = ROOT / "configs" / "paper" / "pendulum.yaml"
    bad.write_text(paper.read_text().replace('theta_dot: "obs[2]"', f'theta_dot: "{quantity}"'))
    with pytest.raises(ConfigError, match=problem):
        load_config(bad)


def test_paper_configs_hold_the_papers_templates() -> None:
    paper = load_config(ROOT / "configs" / "paper" / "pendulum.yaml")
    assert paper.goal == "The state is at angle = 0.00, theta_dot = 0.00"
    assert paper.template.format == "The state is at angle = {theta:.2f}, theta_dot = {theta_dot:.2f}"
    assert paper.reward_transform.kind == "raw"


def test_the_policys_starting_std_reaches_sb3() -> None:
    config = load_config(ROOT / "configs" / "candidates" / "cylinder-v2.yaml")
    assert config.ppo.log_std_init == -1.5
    model = PPO("MlpPolicy", gym.make("Pendulum-v1"), device="cpu", **config.ppo.sb3_kwargs())
    assert model.policy.log_std.detach().numpy().tolist() == [-1.5]
    default = PPO("MlpPolicy", gym.make("Pendulum-v1"), device="cpu", **load_config(PENDULUM).ppo.sb3_kwargs())
    assert default.policy.log_std.detach().numpy().tolist() == [0.0]  # SB3's own start, as the paper's runs had


def test_a_config_names_a_version_of_its_tasks_env(tmp_path: Path) -> None:
    bad = tmp_path / "pendulum.yaml"
    bad.write_text(PENDULUM.read_text().replace("id: Pendulum-v1", "id: LinguaFluid/CylinderWake-v2"))
    with pytest.raises(ConfigError, match=r"task 'pendulum' runs Pendulum-v1, not 'LinguaFluid/CylinderWake-v2'"):
        load_config(bad)
    assert load_config(ROOT / "configs" / "candidates" / "cylinder-v2.yaml").env.id == "LinguaFluid/CylinderWake-v2"


def test_state_dependent_exploration_reaches_sb3() -> None:
    config = load_config(ROOT / "configs" / "candidates" / "cylinder-v2-sde.yaml")
    assert (config.ppo.use_sde, config.ppo.sde_sample_freq) == (True, 120)
    model = PPO("MlpPolicy", gym.make("Pendulum-v1"), device="cpu", **config.ppo.sb3_kwargs())
    assert model.use_sde and model.sde_sample_freq == 120
    assert isinstance(model.policy.action_dist, StateDependentNoiseDistribution)
    # gSDE's log std is one per feature of the policy's last layer, started where the config says
    assert model.policy.log_std.shape == (64, 1) and float(model.policy.log_std.mean()) == config.ppo.log_std_init
    default = PPO("MlpPolicy", gym.make("Pendulum-v1"), device="cpu", **load_config(PENDULUM).ppo.sb3_kwargs())
    assert not default.use_sde and not isinstance(default.policy.action_dist, StateDependentNoiseDistribution)


SHIPPED = [*CONFIGS, *sorted((ROOT / "configs" / "candidates").glob("*.yaml"))]
SAME_REWARD_AS = {"default": "{task}.yaml", "paper's template": "paper/{task}.yaml"}


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_every_shipped_config_carries_its_label(path: Path) -> None:
    """Labels are data: a run records its config's `label`, and nothing looks configs up by content to name one. A
    config labelled as a shipped reward has that reward (the label cannot drift from what it names)."""
    config = load_config(path)
    assert config.label
    if config.label in SAME_REWARD_AS:
        named = load_config(ROOT / "configs" / SAME_REWARD_AS[config.label].format(task=config.task))
        assert config.reward_spec().id == named.reward_spec().id
