"""The paper's table: rows per task and semantic reward, returns aggregated over seeds."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
from linguafluid.trainer.compare import committed_baseline, load_evals, paper_table

ROOT = Path(__file__).resolve().parents[2]


def fake_run(root: Path, name: str, config: str, *, reward: str, seed: int, returns: list[float]) -> Path:
    run = root / name
    run.mkdir(parents=True)
    shutil.copy(ROOT / "configs" / config, run / "config.yaml")
    record = {
        "task": "pendulum",
        "reward": reward,
        "seed": seed,
        "timesteps": 1000,
        "episodes": len(returns),
        "physical_return_mean": float(np.mean(returns)),
        "physical_return_std": float(np.std(returns)),
        "kendall_tau_mean": 0.5,
        "spearman_rho_mean": 0.6,
    }
    (run / "eval.json").write_text(json.dumps(record))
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
