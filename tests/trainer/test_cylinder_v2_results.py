"""The committed `CylinderWake-v2` policies, re-run from their model.zip: the targets of issue "The drag task for
real" that they meet, and the evaluation they were committed with. Slow (a deterministic episode is 120 control
steps, about a minute on one core): `pytest -m slow tests/trainer/test_cylinder_v2_results.py`."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import pytest
from linguafluid.trainer.compare import env_id, env_kwargs
from linguafluid.trainer.records import EvalRecord, RunRecord

from studies.drag_scores import score_policy

pytestmark = pytest.mark.slow

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results"
RUNS = sorted(
    model.parent
    for model in RESULTS.glob("cylinder__*/model.zip")
    if env_id(model.parent / "config.yaml") == "LinguaFluid/CylinderWake-v2"
)
WARM_UPS = [0.0, 6.0]  # the trained one and the unseen xi0 = 6
CASES = [(run, xi0) for run in RUNS for xi0 in WARM_UPS]


def case_id(case: tuple[Path, float]) -> str:
    return f"{case[0].name}-xi0-{case[1]:g}"


@cache
def scores(run: Path, xi0: float) -> dict[str, float]:
    return score_policy(run, run / "model.zip", xi0)[0]


def test_both_rewards_have_finished_runs() -> None:
    assert {RunRecord.read(run).reward for run in RUNS} == {"semantic", "physical"}


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_the_policy_holds_the_late_power_near_zero_inside_the_range(case: tuple[Path, float]) -> None:
    run, xi0 = case
    found = scores(run, xi0)
    assert abs(found["late_cp"]) <= 0.1
    assert found["at_bound"] == 0.0


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_the_committed_evaluation_is_what_the_model_does(case: tuple[Path, float]) -> None:
    run, xi0 = case
    record = EvalRecord.read(run / ("eval.json" if xi0 == 0 else f"eval-xi0-{xi0:g}.json"))
    assert float(record.env_overrides.get("xi0", 0.0)) == xi0
    # the env is deterministic; another CPU's rounding may move a 120-step wake a little
    assert scores(run, xi0)["return"] == pytest.approx(record.physical_return_mean, rel=0.01)


@pytest.mark.parametrize("xi0", WARM_UPS, ids=lambda xi0: f"xi0-{xi0:g}")
def test_semantic_ppo_is_within_ten_percent_of_physical_ppo(xi0: float) -> None:
    by_seed: dict[tuple[int, str], dict[str, float]] = {}  # a pair: one seed, one set of env arguments
    for run in RUNS:
        record = RunRecord.read(run)
        if record.reward == "semantic" and record.reward_label != "default":
            continue  # the target is the default reward's; other templates (the paper's) are compared in the table
        pair = by_seed.setdefault((record.seed, env_kwargs(run / "config.yaml")), {})
        pair[record.reward] = scores(run, xi0)["return"]
    pairs = [returns for returns in by_seed.values() if len(returns) == 2]
    assert pairs
    for returns in pairs:  # returns are negative: within 10% means no more than 10% of |physical| below it
        assert returns["semantic"] >= returns["physical"] - 0.1 * abs(returns["physical"])
