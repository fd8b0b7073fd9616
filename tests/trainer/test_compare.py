"""The paper's table: rows per task and semantic reward, returns aggregated over seeds."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from linguafluid.trainer.compare import committed_baseline, load_evals, paper_table
from linguafluid.trainer.config import load_config
from linguafluid.trainer.records import RunRecord
from linguafluid.trainer.train import run_label

ROOT = Path(__file__).resolve().parents[2]


def fake_run(root: Path, name: str, config: str, *, reward: str, seed: int, returns: list[float]) -> Path:
    run = root / name
    run.mkdir(parents=True)
    shutil.copy(ROOT / "configs" / config, run / "config.yaml")
    record = {
        "run": name,
        "task": "pendulum",
        "reward": reward,
        "seed": seed,
        "timesteps": 1000,
        "episodes": len(returns),
        "physical_return_mean": float(np.mean(returns)),
        "physical_return_std": float(np.std(returns)),
        "semantic_return_mean": 10.0,
        "kendall_tau_mean": 0.5,
        "spearman_rho_mean": 0.6,
        "kendall_tau_first_rollout": 0.5,
        "spearman_rho_first_rollout": 0.6,
        "rollouts_without_ranking": 0,
        "returns": returns,
        "kendall_tau": [0.5] * len(returns),
        "spearman_rho": [0.6] * len(returns),
    }
    (run / "eval.json").write_text(json.dumps(record))
    label = run_label(load_config(run / "config.yaml")) if reward == "semantic" else None
    RunRecord(task="pendulum", reward=reward, seed=seed, reward_label=label).write(run)  # as `train` labels it
    return run


def test_rows_per_semantic_reward_and_means_over_seeds(tmp_path: Path) -> None:
    runs = [
        fake_run(tmp_path, "d0", "pendulum.yaml", reward="semantic", seed=0, returns=[-100, -200]),
        fake_run(tmp_path, "d1", "pendulum.yaml", reward="semantic", seed=1, returns=[-300, -300]),
        fake_run(tmp_path, "p0", "paper/pendulum.yaml", reward="semantic", seed=0, returns=[-1700]),
        fake_run(tmp_path, "f0", "paper/pendulum.yaml", reward="physical", seed=0, returns=[-140]),
        fake_run(tmp_path, "f1", "pendulum.yaml", reward="physical", seed=1, returns=[-160]),
    ]
    lines = paper_table(load_evals(runs)).splitlines()
    default, paper = lines[2], lines[3]
    assert default.startswith("| pendulum | default |") and "-225.0 ± 75.0 (-150.0, -300.0)" in default
    assert paper.startswith("| pendulum | paper's template |") and "-1700.0" in paper
    for row in (default, paper):
        assert "-150.0 ± 10.0 (-140.0, -160.0)" in row  # the physical runs serve both rows
    assert default.endswith("| 2 / 2 |") and paper.endswith("| 1 / 2 |")
    baseline = committed_baseline("pendulum", results=tmp_path)
    assert baseline is None  # the fake runs are not named <task>__physical__*
    (tmp_path / "pendulum__physical__0__x").mkdir()
    shutil.copytree(runs[3], tmp_path / "pendulum__physical__0__x", dirs_exist_ok=True)
    assert "1 seed," in committed_baseline("pendulum", results=tmp_path)


def test_runs_on_two_versions_of_an_env_are_separate_rows(tmp_path: Path) -> None:
    """CylinderWake-v1 and -v2 share the default spec: each version's semantic runs are compared with physical PPO
    on that same version, and the committed baseline of a v2 run is v2's."""
    runs = []
    for version, returns in (("v1", -17.0), ("v2", -25.0)):
        for reward, value in (("semantic", returns - 1), ("physical", returns)):
            name = f"cylinder__{reward}__0__{version}"
            run = fake_run(tmp_path, name, "cylinder.yaml", reward=reward, seed=0, returns=[value])
            config = (run / "config.yaml").read_text().replace("CylinderWake-v1", f"CylinderWake-{version}")
            (run / "config.yaml").write_text(config)
            record = json.loads((run / "eval.json").read_text()) | {"task": "cylinder"}
            (run / "eval.json").write_text(json.dumps(record))
            runs.append(run)
    lines = paper_table(load_evals(runs)).splitlines()[2:]
    assert [line.split(" | ")[0] for line in lines] == ["| cylinder (CylinderWake-v1)", "| cylinder (CylinderWake-v2)"]
    assert "-18.0" in lines[0] and "-17.0" in lines[0] and "-26.0" in lines[1] and "-25.0" in lines[1]
    v2 = committed_baseline("cylinder", results=tmp_path, kind=("LinguaFluid/CylinderWake-v2", "", ""))
    assert v2 is not None and "-25.0" in v2 and "-17.0" not in v2


def explore_with_gsde(config: dict) -> None:
    config["ppo"] |= {"use_sde": True, "sde_sample_freq": 120}


def train_from_two_warm_ups(config: dict) -> None:
    config["env"]["kwargs"] = {"xi0": [0, 12]}


def normalize_as_rl_zoo_does(config: dict) -> None:
    config["ppo"] |= {"normalize": True}


@pytest.mark.parametrize(
    ("variant", "row"),
    [
        (explore_with_gsde, "| pendulum (gSDE exploration)"),
        (train_from_two_warm_ups, "| pendulum (env xi0=[0, 12])"),
        (normalize_as_rl_zoo_does, "| pendulum (VecNormalize)"),
    ],
    ids=["gSDE", "env kwargs", "VecNormalize"],
)
def test_runs_trained_another_way_are_compared_among_themselves(tmp_path: Path, variant, row: str) -> None:
    """The same reward and env trained with state-dependent exploration, or with other make arguments for the env,
    is another row, against physical PPO trained the same way: neither kind's returns leak into the other's."""
    runs = []
    for kind, returns in (("plain", -150.0), ("variant", -130.0)):
        for reward, value in (("semantic", returns - 10), ("physical", returns)):
            run = fake_run(tmp_path, f"{reward}-{kind}", "pendulum.yaml", reward=reward, seed=0, returns=[value])
            if kind == "variant":
                config = yaml.safe_load((run / "config.yaml").read_text())
                variant(config)
                (run / "config.yaml").write_text(yaml.safe_dump(config))
            runs.append(run)
    lines = paper_table(load_evals(runs)).splitlines()[2:]
    assert [line.split(" | ")[:2] for line in lines] == [["| pendulum", "default"], [row, "default"]]
    assert "-160.0" in lines[0] and "-150.0" in lines[0] and "-130.0" not in lines[0]
    assert "-140.0" in lines[1] and "-130.0" in lines[1] and "-150.0" not in lines[1]


def test_the_committed_table_is_what_compare_makes_of_the_committed_runs_and_the_readme_shows_it() -> None:
    results = ROOT / "docs" / "results"
    runs = sorted(path for path in results.glob("*__*__*") if (path / "eval.json").exists())
    table = (results / "table.md").read_text().strip()
    assert paper_table(load_evals(runs)).strip() == table, "rebuild it: linguafluid compare docs/results/*__*__*/"
    readme = (ROOT / "README.md").read_text()
    missing = [row for row in table.splitlines() if row not in readme]
    assert not missing, f"the README's copy of docs/results/table.md is stale: {missing}"


def test_a_run_keeps_the_label_it_trained_under_when_the_configs_change(tmp_path: Path) -> None:
    """run.json's reward_label is fixed when the run starts: a config edited (or a default moved) later relabels
    nothing, and a folder whose record names none is "custom", whatever the configs say now."""
    labelled = fake_run(tmp_path, "old-default", "paper/pendulum.yaml", reward="semantic", seed=0, returns=[-150])
    RunRecord(task="pendulum", reward="semantic", seed=0, reward_label="what it was called").write(labelled)
    unlabelled = fake_run(tmp_path, "older", "paper/pendulum.yaml", reward="semantic", seed=1, returns=[-160])
    RunRecord(task="pendulum", reward="semantic", seed=1).write(unlabelled)
    labels = {e["run"]: e["reward_label"] for e in load_evals([labelled, unlabelled])}
    assert labels == {"old-default": "what it was called", "older": "custom"}
