"""The CleanRL-style example trains end to end through SemanticRewardVector (a short smoke run; the full run's
figures are in the README)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_ppo_example_trains_and_evaluates(embedder_url: str) -> None:
    command = [
        sys.executable,
        str(ROOT / "examples" / "ppo_semantic_pendulum.py"),
        "--url",
        embedder_url,
        "--spec",
        str(ROOT / "configs" / "pendulum.yaml"),
        "--total-timesteps",
        "4096",
        "--num-steps",
        "512",
        "--eval-episodes",
        "2",
    ]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    lines = done.stdout.strip().splitlines()
    assert [line.startswith("step ") for line in lines] == [True, True, False]  # two updates, then the evaluation
    assert "reward requests" in lines[0] and lines[-1].startswith("evaluation: physical return -")
