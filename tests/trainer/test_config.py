"""Task configs load and validate with clear errors."""

from __future__ import annotations

from pathlib import Path

import pytest
from linguafluid.trainer.config import ConfigError, load_config

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = sorted((ROOT / "configs").glob("*.yaml")) + sorted((ROOT / "configs" / "paper").glob("*.yaml"))
PENDULUM = ROOT / "configs" / "pendulum.yaml"


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_shipped_configs_load_with_the_papers_ppo(path: Path) -> None:
    config = load_config(path)
    assert config.task == path.stem and config.goal
    ppo = config.ppo
    assert (ppo.learning_rate, ppo.gamma, ppo.gae_lambda, ppo.clip_range) == (3e-4, 0.99, 0.95, 0.2)
    assert (ppo.n_steps, ppo.batch_size, ppo.n_epochs, ppo.net_arch) == (2048, 64, 10, [64, 64])
    assert (ppo.ent_coef, ppo.vf_coef, ppo.max_grad_norm) == (0.01, 0.5, 0.5)
    assert config.timesteps == 1_000_000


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
