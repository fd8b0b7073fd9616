"""A task is one module, `linguafluid.sim.tasks.<name>`: the registry collects them; every config and the compose
file's workers agree with it; no package file but the task's own modules names the task in code; and a toy task
written as one module, and nothing else, is served, trained and plotted by the commands."""

from __future__ import annotations

import ast
import json
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml
from linguafluid.sim.tasks import SHIPPED, TASKS, task_for

from tests.sim.workers import workers

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = {"linguafluid": ROOT / "services", "linguafluid.proto": ROOT / "proto"}
COMPOSE = yaml.safe_load((ROOT / "docker-compose.yml").read_text())["services"]
CONFIGS = sorted([*(ROOT / "configs").glob("*.yaml"), *(ROOT / "configs" / "paper").glob("*.yaml")])


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_config_names_a_registered_task_and_its_env(path: Path) -> None:
    config = yaml.safe_load(path.read_text())
    assert config["task"] in TASKS, f"{path.name}: task {config['task']!r} is not in the registry"
    assert config["env"]["id"] == TASKS[config["task"]].env_id


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_every_task_has_its_configs_worker_and_plot(name: str) -> None:
    task = TASKS[name]
    assert (ROOT / "configs" / f"{name}.yaml").exists() and (ROOT / "configs" / "paper" / f"{name}.yaml").exists()
    command = COMPOSE[f"sim-{name}"]["command"]
    assert command[command.index("--task") + 1] == name
    assert "--envs" not in command  # the worker takes the record's worker_envs: the compose file restates nothing
    assert task.rollout_panels is not None and task.rollout_panels.__module__ == f"linguafluid.sim.tasks.{name}"
    assert task.state_box is not None  # the prompt lab's sampler, rest state and goal
    assert task.versions[0] == task.env_id and set(task.registrations) <= set(task.versions)


def test_every_worker_in_the_compose_file_is_a_shipped_task_or_the_generic_one() -> None:
    workers_ = [name for name in COMPOSE if name.startswith("sim-")]
    assert sorted(workers_) == sorted([*(f"sim-{name}" for name in SHIPPED), "sim-gym"])
    assert "--env-id" in COMPOSE["sim-gym"]["command"]
    derived = task_for(env_id="CartPole-v1")
    assert derived.derived and derived.physical_metric == "reward" and derived.name not in TASKS
    assert derived.state_box is None and derived.rollout_panels is None


# every config but configs/prompt-search/ (files of templates the lab reads, not configs)
SHIPPED_CONFIGS = sorted(p for p in (ROOT / "configs").rglob("*.yaml") if "prompt-search" not in p.parts)


@pytest.mark.parametrize("path", SHIPPED_CONFIGS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_shipped_config_loads(path: Path) -> None:
    from linguafluid.trainer.config import load_config

    config = load_config(path)
    assert config.sim_task.check_env_id(config.env.id) == yaml.safe_load(path.read_text())["env"]["id"]


# --- a task is named in its own modules only ---------------------------------------------------------------------

REGISTRY = "linguafluid.sim.tasks"
# a word of the task's in a module that is not the task's, for another reason than the task (each with its reason)
ELSEWHERE = {("burgers", "linguafluid.sim.envs.controlgym_pde"): "controlgym's own Burgers env, a PDE of its suite"}


def _module_files() -> dict[str, Path]:
    files = {}
    for package, folder in PACKAGE.items():
        for path in folder.rglob("*.py"):
            if path.name.endswith("_pb2.py") or (package == "linguafluid" and path.is_relative_to(ROOT / "proto")):
                continue
            parts = list(path.relative_to(folder).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            files[".".join([package, *parts])] = path
    return files


def _words(text: str) -> set[str]:
    """The lower-case words of an identifier or a string: CylinderWakeEnv -> cylinder, wake, env."""
    spaced = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", " ", text)
    return {word.lower() for word in re.split(r"[^A-Za-z0-9]+", spaced) if word}


def _code_words(tree: ast.Module) -> set[str]:
    """Words of the module's code: identifiers, imported names and string literals, not comments or docstrings."""
    docstrings = {
        id(node.body[0].value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef)
        and node.body
        and isinstance(node.body[0], ast.Expr)
        and isinstance(node.body[0].value, ast.Constant)
    }
    words: set[str] = set()
    for node in ast.walk(tree):
        texts: list[str | None] = []
        if isinstance(node, ast.Name):
            texts = [node.id]
        elif isinstance(node, ast.Attribute):
            texts = [node.attr]
        elif isinstance(node, ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            texts = [node.name]
        elif isinstance(node, ast.alias):
            texts = [node.name, node.asname]
        elif isinstance(node, ast.ImportFrom):
            texts = [node.module]
        elif isinstance(node, ast.arg | ast.keyword):
            texts = [node.arg]
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docstrings:
            texts = [node.value]
        for text in texts:
            words |= _words(text or "")
    return words


def _imports(module: str, tree: ast.Module, known: set[str]) -> set[str]:
    """The package modules `module` imports, anywhere in its code (lazy imports too)."""
    found = set()
    for node in ast.walk(tree):
        names = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join([*module.split(".")[: -node.level], *([base] if base else [])])
            names = [base, *(f"{base}.{alias.name}" for alias in node.names)]
        found |= {name for name in names if name in known}
    return found


def _own_modules(files: dict[str, Path], trees: dict[str, ast.Module]) -> dict[str, set[str]]:
    """Each task's own modules: its task module and what that imports, directly or not (its entry points too),
    that no other task's module reaches; the registry and the modules every task shares are nobody's own."""
    known = set(files)
    reach = {}
    for name, task in SHIPPED.items():
        start = f"{REGISTRY}.{name}"
        points = [point for r in task.registrations.values() for point in (r.entry_point, r.vector_entry_point)]
        entries = {point.split(":")[0] for point in points if point}
        seen, todo = set(), [start, *entries]
        while todo:
            module = todo.pop()
            if module in seen or module not in known or module == REGISTRY:
                continue
            seen.add(module)
            todo += _imports(module, trees[module], known)
        reach[name] = seen
    shared = {name: set().union(*(reach[other] for other in reach if other != name)) for name in reach}
    return {name: seen - shared[name] for name, seen in reach.items()}


def test_no_package_file_but_its_own_modules_and_the_registry_names_a_task() -> None:
    files = _module_files()
    trees = {module: ast.parse(path.read_text()) for module, path in files.items()}
    own = _own_modules(files, trees)
    assert all(f"{REGISTRY}.{name}" in own[name] for name in SHIPPED)
    assert "linguafluid.sim.envs.burgers" in own["burgers"] and "linguafluid.sim.envs.wake_batch" in own["cylinder"]
    words = {module: _code_words(tree) for module, tree in trees.items()}
    for name in SHIPPED:
        naming = {module for module, found in words.items() if name in found}
        strays = naming - own[name] - {REGISTRY} - {module for (task, module) in ELSEWHERE if task == name}
        assert not strays, f"task {name!r} is named in code outside its own modules: {sorted(strays)}"
        assert f"{REGISTRY}.{name}" in naming  # the check reads code: the task's own module does name it
    assert not any(name in words[REGISTRY] for name in SHIPPED), "the registry finds the task modules, naming none"


# --- a task of one module ----------------------------------------------------------------------------------------

TOY_MODULE = '''
"""A toy task, all in one module: a point on a line that the action pushes, its record, state box, panels, frame."""
import os

import gymnasium as gym
import numpy as np
from linguafluid.sim.state_boxes import StateBox
from linguafluid.sim.task_record import Registration, SimTask


class LineEnv(gym.Env):
    def __init__(self):
        self.observation_space = gym.spaces.Box(-10.0, 10.0, (1,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x = float(self.np_random.uniform(-5.0, 5.0))
        return np.array([self.x], np.float32), {"distance": abs(self.x)}

    def step(self, action):
        self.x = float(np.clip(self.x + float(action[0]), -10.0, 10.0))
        return np.array([self.x], np.float32), -abs(self.x), False, False, {"distance": abs(self.x)}

    def image(self):
        picture = np.zeros((8, 21, 3), np.uint8)
        picture[:, int(round(self.x)) + 10] = 255
        return picture


def panels(trace):
    from linguafluid.sim.panels import stacked

    figure, axes = stacked(2, 5)
    axes[0].plot(trace.steps, [info["distance"] for info in trace.info])
    with open(os.environ["TOY_PANELS_OUT"], "a") as out:  # so the test sees this function drew the plot
        out.write(f"{len(trace.steps)}\\n")
    return figure, axes[1]


def _point(values):
    return np.array([values["x"]], np.float32), {"distance": abs(values["x"])}, -abs(values["x"])


TASK = SimTask(
    "toy",
    "Toy/Line-v0",
    physical_metric="distance",
    registrations={"Toy/Line-v0": Registration(f"{__name__}:LineEnv", max_episode_steps=20)},
    state_box=StateBox({"x": (-10.0, 10.0)}, {"x": 5.0}, {"x": 0.0}, {"x": 1.0}, _point),
    rollout_panels=panels,
    worker_envs=2,
)
'''

TOY_CONFIG = """
task: toy
label: "toy"
goal: "The point is at the origin"
template: {format: "The point is at x = {x}", quantities: {x: "obs[0]"}}
env: {id: Toy/Line-v0, n_envs: 2}
ppo: {n_steps: 64, batch_size: 32, n_epochs: 1, net_arch: [8]}
timesteps: 128
"""


@pytest.fixture
def toy_task(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The toy module and its config in tmp_path; LF_TASK_MODULES names it for every process started after."""
    (tmp_path / "toy_task.py").write_text(textwrap.dedent(TOY_MODULE))
    (tmp_path / "toy.yaml").write_text(TOY_CONFIG)
    monkeypatch.setenv("PYTHONPATH", str(tmp_path))
    monkeypatch.setenv("LF_TASK_MODULES", "toy_task")
    monkeypatch.setenv("TOY_PANELS_OUT", str(tmp_path / "panels.txt"))
    return tmp_path


def _linguafluid(*arguments: str) -> subprocess.CompletedProcess[str]:
    command = [str(Path(sys.executable).parent / "linguafluid"), *arguments]
    return subprocess.run(command, capture_output=True, text=True, timeout=300)


def test_a_task_of_one_module_is_registered_drawn_and_sampled(toy_task: Path) -> None:
    code = """
import gymnasium as gym
from linguafluid.sim.tasks import TASKS, task_for
task = task_for(env_id="Toy/Line-v0")
env = task.make()
env.reset(seed=0)
assert task is TASKS["toy"] and gym.spec("Toy/Line-v0").max_episode_steps == 20
assert task.frame(env).shape == (8, 21, 3) and task.make_vec(3).num_envs == 3
print(task.state_box.point({"x": -2.0})[2])
"""
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and result.stdout.strip() == "-2.0", result.stderr


def test_a_task_of_one_module_trains_on_its_worker_and_plots_its_panels(toy_task: Path, embedder_url: str) -> None:
    """Its worker (`linguafluid sim --task toy`, a real Zenoh session), semantic PPO on it (the real embedder), the
    evaluation's plot with the module's own panels, and the prompt lab over its state box."""
    with workers("toy", [("t0", 2)]) as procs:
        trained = _linguafluid(
            "train", "--config", str(toy_task / "toy.yaml"), "--connect", procs[0].endpoint, "--embedder",
            embedder_url, "--runs", str(toy_task / "runs"), "--no-progress", "--threads", "1",
        )  # fmt: skip
        assert trained.returncode == 0, trained.stderr[-3000:]
    (run,) = (toy_task / "runs").iterdir()
    assert yaml.safe_load((run / "config.yaml").read_text())["task"] == "toy"
    evaluated = _linguafluid("evaluate", str(run), "--episodes", "2", "--embedder", embedder_url)
    assert evaluated.returncode == 0, evaluated.stderr[-3000:]
    assert (run / "plots" / "rollout.png").stat().st_size > 1000
    assert (toy_task / "panels.txt").read_text().split() == ["20"]  # its panels drew the 20-step rollout
    # the prompt lab judges its reward over the module's state box (its coordinate, rest state and goal)
    judged = _linguafluid(
        "prompts", "--config", str(toy_task / "toy.yaml"), "--embedder", embedder_url, "--states", "100",
        "--grid", "9", "--out", str(toy_task / "prompts"),
    )  # fmt: skip
    assert judged.returncode == 0, judged.stderr[-3000:]
    report = json.loads((toy_task / "prompts" / "report.json").read_text())
    (candidate,) = report["candidates"]
    assert report["task"] == "toy" and [profile["coordinate"] for profile in candidate["profiles"]] == ["x"]
    assert candidate["box_kendall_tau"] is not None and "rest_reward" in candidate["attractor"]


def test_a_task_module_without_a_record_is_refused_by_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "not_a_task.py").write_text("X = 1\n")
    monkeypatch.setenv("PYTHONPATH", str(tmp_path))
    monkeypatch.setenv("LF_TASK_MODULES", "not_a_task")
    result = _linguafluid("sim", "--task", "toy")
    assert result.returncode != 0 and "task module 'not_a_task' defines no TASK" in result.stderr
