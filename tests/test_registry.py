"""The task registry (linguafluid.sim.tasks) is the one place a task is declared: every config, the compose file's
workers and the commands that pick a task agree with it."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from linguafluid.sim import panels
from linguafluid.sim.tasks import GYM_PROFILE, TASKS, task_for

ROOT = Path(__file__).resolve().parents[1]
COMPOSE = yaml.safe_load((ROOT / "docker-compose.yml").read_text())["services"]
CONFIGS = sorted([*(ROOT / "configs").glob("*.yaml"), *(ROOT / "configs" / "paper").glob("*.yaml")])


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_config_names_a_registered_task_and_its_env(path: Path) -> None:
    config = yaml.safe_load(path.read_text())
    assert config["task"] in TASKS, f"{path.name}: task {config['task']!r} is not in the registry"
    assert config["env"]["id"] == TASKS[config["task"]].env_id


@pytest.mark.parametrize("name", sorted(TASKS))
def test_every_task_has_its_configs_worker_and_plot(name: str) -> None:
    task = TASKS[name]
    assert (ROOT / "configs" / f"{name}.yaml").exists() and (ROOT / "configs" / "paper" / f"{name}.yaml").exists()
    service = COMPOSE[task.compose_service]
    command = service["command"]
    assert command[command.index("--task") + 1] == name
    assert int(command[command.index("--envs") + 1]) == task.worker_envs
    assert service.get("profiles") == ([task.compose_profile] if task.compose_profile else None)
    assert task.rollout_panels != "rewards_only" and callable(getattr(panels, task.rollout_panels))  # its own panels
    assert task.state_box is not None  # the prompt lab's sampler, rest state and goal


def test_every_worker_in_the_compose_file_is_a_registered_task_or_the_generic_one() -> None:
    workers = [name for name in COMPOSE if name.startswith("sim-")]
    assert sorted(workers) == sorted([*(task.compose_service for task in TASKS.values()), "sim-gym"])
    generic = COMPOSE["sim-gym"]
    assert generic["profiles"] == [GYM_PROFILE] and "--env-id" in generic["command"]
    derived = task_for(env_id="CartPole-v1")
    assert derived.derived and derived.compose_profile == GYM_PROFILE and derived.physical_metric == "reward"
    assert derived.state_box is None and derived.rollout_panels == "rewards_only"


# every config but configs/prompt-search/ (files of templates the lab reads, not configs)
SHIPPED = sorted(p for p in (ROOT / "configs").rglob("*.yaml") if "prompt-search" not in p.parts)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_shipped_config_loads(path: Path) -> None:
    from linguafluid.trainer.config import load_config

    config = load_config(path)
    assert config.sim_task.check_env_id(config.env.id) == yaml.safe_load(path.read_text())["env"]["id"]
