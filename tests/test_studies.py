"""The research studies (`studies/`): each still runs as a module and parses its arguments, and the logic their
results rest on (reading recorded cases, the checkpoint ledger, episode phases, the ranking check)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pytest
from linguafluid.sim.trace import RolloutTrace
from linguafluid.spec import RewardSpec
from linguafluid.trainer.records import EvalRecord

from tests.test_bench import help_of

ROOT = Path(__file__).resolve().parents[1]
STUDIES = sorted(p.stem for p in (ROOT / "studies").glob("*.py") if not p.name.startswith("_"))


@pytest.fixture(scope="module")
def help_runs() -> dict[str, dict[str, object]]:
    return help_of([f"studies.{name}" for name in STUDIES])


@pytest.mark.parametrize("name", [n for n in STUDIES if n != "drag_scores"])  # drag_scores: a library
def test_study_runs_as_a_module_and_parses_its_arguments(name: str, help_runs: dict[str, dict[str, object]]) -> None:
    run = help_runs[f"studies.{name}"]
    assert run["status"] == 0, str(run["stderr"])[-2000:]
    assert "usage:" in str(run["stdout"])


def test_the_open_loop_study_reads_its_cases_and_refuses_malformed_ones() -> None:
    from studies.cylinder_open_loop import schedule

    assert schedule("22") == (22.0, 0, 22.0)
    assert schedule("10:20,22") == (10.0, 20, 22.0)
    for bad in ("ten", "10:20", "10:x,22"):
        with pytest.raises(SystemExit, match="a case is 'xi' or 'xi1:k,xi2'"):
            schedule(bad)


def evaluation(xi0: float, semantic_return: float) -> EvalRecord:
    """An eval.json record of one deterministic episode from warm-up xi0 (the physical side is not read here)."""
    overrides = {"xi0": xi0} if xi0 else {}
    return EvalRecord(
        run="cylinder__semantic__0__20261216-163344",
        task="cylinder",
        reward="semantic",
        seed=0,
        timesteps=60000,
        episodes=1,
        env_overrides=overrides,
        physical_return_mean=-25.0,
        physical_return_std=0.0,
        semantic_return_mean=semantic_return,
        kendall_tau_mean=None,
        spearman_rho_mean=None,
        kendall_tau_first_rollout=None,
        spearman_rho_first_rollout=None,
        rollouts_without_ranking=1,
        returns=[-25.0],
        kendall_tau=[None],
        spearman_rho=[None],
    )


def test_the_episode_ranking_checks_a_policy_against_its_own_evaluation(tmp_path: Path) -> None:
    from studies.cylinder_episode_ranking import (
        SPECS,
        check_against_evaluation,
        evaluated_semantic_return,
        rank_of,
        reads_only_cp,
    )

    evaluation(xi0=0, semantic_return=15.5).write(tmp_path / "eval.json")
    evaluation(xi0=6, semantic_return=13.0).write(tmp_path / "eval-xi0-6.json")
    assert evaluated_semantic_return(tmp_path, 0.0) == 15.5
    assert evaluated_semantic_return(tmp_path, 6.0) == 13.0
    assert evaluated_semantic_return(tmp_path, 3.0) is None
    check_against_evaluation(tmp_path, 6.0, 13.0)
    check_against_evaluation(tmp_path, 3.0, 99.0)  # nothing recorded there: nothing to disagree with
    with pytest.raises(SystemExit, match=r"semantic return 13\.1000 here, 13\.0000 in its eval"):
        check_against_evaluation(tmp_path, 6.0, 13.1)
    assert rank_of(2.0, [1.0, 2.0, 3.0, 4.0]) == 3
    # the open-loop cases recorded C_P alone: a spec that reads more cannot be scored on them
    assert all(reads_only_cp(RewardSpec.from_file(path)) for path in SPECS.values())
    assert not reads_only_cp(RewardSpec.from_file(ROOT / "configs" / "pendulum.yaml"))


def test_the_checkpoint_ledger_replaces_a_rescored_row_and_keeps_the_rest(tmp_path: Path) -> None:
    from studies.cylinder_checkpoints import clipped, plot_history, policy_steps, record, run_label

    run = tmp_path / "cylinder__semantic__1__x"
    run.mkdir()
    recorded = {"task": "cylinder", "reward": "semantic", "seed": 1, "timesteps": 60000, "reward_label": "default"}
    (run / "run.json").write_text(json.dumps(recorded))  # the label as `train` records it
    (run / "config.yaml").write_text((ROOT / "configs" / "candidates" / "cylinder-v2-sde.yaml").read_text())
    assert run_label(run) == "semantic (default), seed 1, gSDE exploration"  # the default reward, explored with gSDE
    (run / "config.yaml").write_text((ROOT / "configs" / "candidates" / "cylinder-v2-two-warmups.yaml").read_text())
    assert run_label(run) == "semantic (default), seed 1, xi0=[0, 12]"  # trained from two warm-ups
    assert policy_steps(run, run / "checkpoints" / "rl_model_4800_steps.zip") == 4800
    assert policy_steps(run, run / "model.zip") == 60000
    ledger = tmp_path / "scores.json"

    def row(steps: int, xi0: float, value: float) -> dict:
        return {"run": run.name, "label": "semantic, seed 1", "steps": steps, "xi0": xi0, "return": value}

    ledger.write_text("")  # an empty ledger is an empty list
    record(ledger, [row(4800, 0.0, -30.0), row(4800, 6.0, -31.0)])
    record(ledger, [row(4800, 0.0, -29.0), row(9600, 0.0, -27.0)])
    rows = json.loads(ledger.read_text())
    assert [(r["steps"], r["xi0"], r["return"]) for r in rows] == [
        (4800, 0.0, -29.0),
        (9600, 0.0, -27.0),
        (4800, 6.0, -31.0),
    ]
    # a collapsed episode is drawn on the history's floor and kept, with its value, among the points below it
    assert clipped([(4800, -29.0), (9600, -123.15)], floor=-60.0) == ([-29.0, -60.0], [(9600, -123.15)])
    record(ledger, [row(14400, 6.0, -123.15)])
    plot_history(ledger, tmp_path / "history.png")
    assert (tmp_path / "history.png").stat().st_size > 10_000


def test_the_episode_phases_split_a_trace_into_quarters_and_name_their_policies(tmp_path: Path) -> None:
    from studies.cylinder_episode_phases import hold_after, open_loop_trace, phases, resolve, step_series

    # 10 control steps: rewards 0..-9, xi 10..19 (one control cylinder per step), C_P = -reward / 10
    trace = RolloutTrace(
        physical=[-float(k) for k in range(10)],
        action=[np.array([10.0 + k]) for k in range(10)],
        info=[{"C_P": k / 10} for k in range(10)],
    )
    parts = phases(step_series(trace))
    assert [p["reward"] for p in parts] == [-3.0, -12.0, -13.0, -17.0]  # steps 0-2, 3-5, 6-7, 8-9
    assert [p["xi"] for p in parts] == [11.0, 14.0, 16.5, 18.5]
    assert sum(p["reward"] for p in parts) == sum(trace.physical)
    assert parts[-1]["C_P"] == pytest.approx(0.85)
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    (run / "checkpoints" / "rl_model_480_steps.zip").write_bytes(b"")
    (run / "checkpoints" / "rl_model_960_steps.zip").write_bytes(b"")
    assert resolve(f"{run}@480") == (run, run / "checkpoints" / "rl_model_480_steps.zip")
    assert resolve(str(run)) == (run, run / "checkpoints" / "rl_model_960_steps.zip")  # unfinished: the latest
    with pytest.raises(SystemExit, match=r"rl_model_720_steps\.zip: no such checkpoint"):
        resolve(f"{run}@720")
    with pytest.raises(SystemExit, match="a policy is RUN or RUN@STEPS"):
        resolve(f"{run}@latest")
    # the open-loop study's schedule "10 for 20 steps, then 22", as a trace: its reward is -|C_P|, its xi the schedule
    schedule = open_loop_trace("10:20,22", 0.0)
    xi = [float(step[0]) for step in schedule.action]
    assert xi[:20] == [10.0] * 20 and set(xi[20:]) == {22.0}
    assert schedule.physical == [-abs(info["C_P"]) for info in schedule.info]
    assert sum(schedule.physical) == pytest.approx(-22.31, abs=0.005)  # its return in cylinder-v2-open-loop.md
    with pytest.raises(SystemExit, match="no case '21' from xi0 = 0"):
        open_loop_trace("21", 0.0)
    assert hold_after("60,20") == (60, 20.0)  # --then: 60 steps of the policy, then xi = 20
    with pytest.raises(argparse.ArgumentTypeError, match="--then is K,XI"):
        hold_after("60")


def test_the_ranking_check_spans_the_order_first_and_last_included() -> None:
    import itertools

    from studies.ranking_check import spanning

    places = spanning(47, 8)
    assert len(places) == 8 and places[0] == 0 and places[-1] == 46
    assert all(b - a >= 6 for a, b in itertools.pairwise(places))  # evenly between
    assert spanning(5, 8) == [0, 1, 2, 3, 4]  # fewer candidates than asked: all of them
