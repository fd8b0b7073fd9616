"""The committed runs of tasks the project does not ship (docs/results/<Gymnasium id>__*) are re-checkable from
what is committed: each model.zip, rolled out deterministically on the first evaluation seed with the env its
config names, gives the return and the ending its eval.json records."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from linguafluid.trainer.config import load_config
from linguafluid.trainer.envs import make_env
from linguafluid.trainer.evaluate import load_policy, rollout

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results"
OURS = ("pendulum", "burgers", "cylinder")
RUNS = sorted(
    run
    for run in [*RESULTS.glob("*__*__*"), *RESULTS.glob("proposal-ranking/*__*__*")]
    if not run.name.startswith(OURS) and (run / "eval.json").exists()
)


def test_there_are_committed_runs_of_tasks_not_ours() -> None:
    assert {run.name.split("__")[0] for run in RUNS} >= {"Acrobot-v1"}


@pytest.mark.parametrize("run", RUNS, ids=lambda run: str(run.relative_to(RESULTS)))
def test_the_committed_evaluation_is_what_the_committed_policy_does(run: Path) -> None:
    config = load_config(run / "config.yaml")
    recorded = json.loads((run / "eval.json").read_text())
    env = make_env(config)
    try:
        trace = rollout(load_policy(run / "model.zip"), env, seed=10_000)
    finally:
        env.close()
    assert sum(trace.physical) == pytest.approx(recorded["returns"][0], abs=1e-6)
    assert trace.terminated == recorded["terminated"][0]
