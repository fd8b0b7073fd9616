"""`prompts propose` checks its goal and quantities before any rollout: one line naming the fault, within a
second (the rollouts that came first took 14-45 s)."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from linguafluid.spec.quantities import parse_quantity, quantity_values
from linguafluid.trainer.config import ConfigError
from linguafluid.trainer.prompts.propose import propose

GOAL = "The pendulum is upright and still"


@pytest.mark.parametrize(
    ("goal", "quantity", "message"),
    [
        ("", "angle=obs[0]", "--goal is empty"),
        ("   ", "angle=obs[0]", "--goal is empty"),
        ("x" * 100_000, "angle=obs[0]", "--goal has 100,000 characters; a goal sentence has at most 2,000"),
        (GOAL, "energy=mean(obs[0]", "'(' was never closed"),
        (GOAL, 'energy=info["enrgy"]', "KeyError: 'enrgy'"),
        (GOAL, "energy=obs", "the value has shape (3,), not a scalar"),
        (GOAL, "energy=foo(obs)", "only atan2, sqrt"),
    ],
)
def test_a_bad_goal_or_quantity_is_one_line_before_any_rollout(goal: str, quantity: str, message: str) -> None:
    started = time.perf_counter()
    with pytest.raises(ConfigError) as raised:
        propose("Pendulum-v1", goal, [parse_quantity(quantity)], client=None, rollout_steps=12_000)  # type: ignore[arg-type]
    assert time.perf_counter() - started < 1.0
    assert message in str(raised.value) and "\n" not in str(raised.value)


def test_a_vector_quantity_reduced_by_a_vector_function_is_accepted() -> None:
    """`mean(obs ** 2)`: powers over a vector are taken element by element (it said 'only 0-dimensional arrays')."""
    values = quantity_values([parse_quantity("energy=mean(obs ** 2)")], np.array([[1.0, 2.0, 3.0]]), [{}])
    assert values[0, 0] == pytest.approx(14 / 3)


def test_the_command_line_says_it_in_one_line() -> None:
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "linguafluid.trainer",
            "prompts",
            "propose",
            "--env-id",
            "Pendulum-v1",
            "--goal",
            "",
            "--quantity",
            "angle=obs[0]",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 1
    assert result.stderr.strip().count("\n") == 0 and "--goal is empty" in result.stderr, result.stderr


def test_threads_sets_torchs_and_a_bad_count_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import torch
    from linguafluid.trainer.__main__ import main

    before = torch.get_num_threads()
    arguments = ["train", "--env-id", "CartPole-v1", "--reward", "physical", "--local", "--timesteps", "64"]
    arguments += ["--runs", str(tmp_path / "runs"), "--no-progress"]
    try:
        main([*arguments, "--threads", "1"])
        assert torch.get_num_threads() == 1
        with pytest.raises(SystemExit) as stopped:
            main([*arguments, "--threads", "0"])
    finally:
        torch.set_num_threads(before)
    assert stopped.value.code == 1 and "--threads must be at least 1, not 0" in capsys.readouterr().err
    assert len(list((tmp_path / "runs").iterdir())) == 1  # the refused run made no folder
