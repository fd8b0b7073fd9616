"""`prompts propose --refine`: candidates judged by short training on Optuna, the winner chosen by trained fitness.

CartPole-v1 with a tiny budget, the real MiniLM model over real HTTP, real PPO. The proxy is made to mislead: it
pays for the pole's tilt (`--proxy abs(obs[2])`), so the candidates it ranks first reward falling. Training shows
it, and refinement must choose against the ranking. Two trial processes share one journal file; a stopped run
resumes from the storage."""

from __future__ import annotations

import json
from pathlib import Path

import optuna
import pytest
from linguafluid.trainer.__main__ import main
from linguafluid.trainer.config import load_config
from linguafluid.trainer.prompts.refine import family, refined_label, spanning_choice
from linguafluid.trainer.prompts.trials import RefineSettings, open_storage, round_study

pytestmark = pytest.mark.timeout(900)

BUDGET = ["--budget", "1024", "--rungs", "2", "--keep", "4", "--episodes", "5"]


def _propose(out: Path, embedder_url: str, *extra: str) -> None:
    main(
        [
            "prompts", "propose", "--env-id", "CartPole-v1", "--goal", "The pole stands upright",
            "--quantity", "tilt=abs(obs[2])", "--proxy", "abs(obs[2])", "--rollout-steps", "2000", "--states", "300",
            "--embedder", embedder_url, "--out", str(out), *BUDGET, *extra,
        ]
    )  # fmt: skip


@pytest.fixture(scope="module")
def refined(tmp_path_factory: pytest.TempPathFactory, embedder_url: str) -> Path:
    out = tmp_path_factory.mktemp("refine") / "cartpole"
    _propose(out, embedder_url, "--refine", "1", "--parallel", "2")
    return out


def test_the_winner_is_chosen_by_trained_fitness_not_by_the_proxy(refined: Path) -> None:
    record = json.loads((refined / "refine.json").read_text())
    trials = record["trials"]
    proposals = json.loads((refined / "round-0" / "proposals.json").read_text())["proposals"]
    spanned = {p["rank"] for p in spanning_choice(proposals, 4)}
    assert len(trials) == 4 and {t["rank"] for t in trials} == spanned
    assert {family(p) for p in proposals if p["rank"] in spanned} == {"words", "numbers"}  # both kinds trained
    full = [t for t in trials if t["steps"] == 2048]
    assert full and all(t["fitness"] is not None for t in full)
    winner = record["winner"]
    assert winner["fitness"] == max(t["fitness"] for t in full)
    first = next(t for t in trials if t["rank"] == 1)
    assert first["fitness"] < winner["fitness"] and winner["rank"] != 1  # the proxy's first choice trained worse
    config = load_config(refined / "config.yaml")
    assert config.reward_spec().id == winner["spec_id"] and config.label == "refined"  # the results table's row
    assert (refined / "plots" / "fitness-by-round.png").stat().st_size > 0
    report = (refined / "report.md").read_text()
    assert "## Round 0" in report and f"| {winner['rank']} | {winner['name']} |" in report


def test_two_processes_took_the_trials_from_one_storage(refined: Path) -> None:
    study = round_study(open_storage(str(refined / "trials.journal")), 0, _settings())
    processes = {t.user_attrs["pid"] for t in study.trials if "pid" in t.user_attrs}
    assert len(processes) == 2


def test_a_stopped_refine_run_resumes_from_its_storage(refined: Path, embedder_url: str) -> None:
    """Round 0 is kept as the storage holds it (no trial trained again); a trial left running is tried again."""
    study = round_study(open_storage(str(refined / "trials.journal")), 0, _settings())
    before = {t.number: t.state for t in study.trials}
    _propose(refined, embedder_url, "--refine", "2")
    study = round_study(open_storage(str(refined / "trials.journal")), 0, _settings())
    assert {t.number: t.state for t in study.trials} == before
    record = json.loads((refined / "refine.json").read_text())
    assert {t["round"] for t in record["trials"]} == {0, 1}
    assert not {t["spec_id"] for t in record["trials"] if t["round"] == 1} & {
        t["spec_id"] for t in record["trials"] if t["round"] == 0
    }  # a candidate trained once is not trained again
    proposals = json.loads((refined / "round-1" / "proposals.json").read_text())
    assert proposals["state_sources"].get("trained", 0) > 0  # the best policies' states joined round 1's rollouts


def test_a_trials_fitness_is_the_mean_over_its_seeds(tmp_path: Path, embedder_url: str) -> None:
    """--seeds 2: each rung trains two seeds (0 and 1) of the candidate, and the fitness it reports is their mean."""
    out = tmp_path / "seeds"
    main(
        [
            "prompts", "propose", "--env-id", "CartPole-v1", "--goal", "The pole stands upright",
            "--quantity", "tilt=abs(obs[2])@0", "--rollout-steps", "1000", "--states", "200", "--embedder",
            embedder_url, "--out", str(out), "--refine", "1", "--budget", "512", "--rungs", "1", "--keep", "1",
            "--episodes", "3", "--seeds", "2",
        ]
    )  # fmt: skip
    runs = sorted((out / "round-0" / "runs").iterdir())
    assert [json.loads((run / "run.json").read_text())["seed"] for run in runs] == [0, 1]
    returns = [json.loads((run / "eval.json").read_text())["physical_return_mean"] for run in runs]
    (trial,) = json.loads((out / "refine.json").read_text())["trials"]
    assert trial["fitness"] == pytest.approx(sum(returns) / 2)
    # a fitness ranks policies: no zero- or random-action episodes, no plots, at every rung
    assert all(json.loads((run / "eval.json").read_text())["baselines"] is None for run in runs)
    assert not any((run / "plots" / "rollout.png").exists() for run in runs)


def test_resuming_with_other_trial_settings_is_one_line(
    refined: Path, embedder_url: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """The storage keeps the settings its trials were trained with; asking for another budget is refused."""
    with pytest.raises(SystemExit) as stopped:
        _propose(refined, embedder_url, "--refine", "2", "--budget", "2048")
    error = capsys.readouterr().err
    assert stopped.value.code == 1 and "holds trials trained with --budget 1024 (not 2048)" in error


def test_a_trial_left_running_by_a_stopped_run_is_tried_again(tmp_path: Path) -> None:
    from linguafluid.trainer.prompts.trials import retry_stale_trials

    study = round_study(open_storage(str(tmp_path / "trials.journal")), 0, _settings())
    study.enqueue_trial({"rank": 3})
    stopped = study.ask()  # what a killed process leaves: a trial running, nobody running it
    assert stopped.params == {} and study.trials[stopped.number].system_attrs["fixed_params"] == {"rank": 3}
    assert retry_stale_trials(study) == 1
    states = [t.state for t in study.trials]
    assert states == [optuna.trial.TrialState.FAIL, optuna.trial.TrialState.WAITING]
    assert study.trials[1].system_attrs["fixed_params"] == {"rank": 3}


def _settings() -> RefineSettings:
    return RefineSettings(rounds=1, budget=1024, rungs=2, keep=4)


def test_a_refine_setting_out_of_range_is_one_line_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as stopped:
        _propose(tmp_path / "out", "http://127.0.0.1:9", "--refine", "1", "--keep", "0")
    assert stopped.value.code == 1 and "--keep must be at least 1, not 0" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_the_trials_span_what_the_candidates_read() -> None:
    """The best-ranked of each family first, then each one's second, each tier in rank order (the order the trials
    run in); fewer families than `keep` fill from the best of each in turn."""
    kinds = ["weighted"] * 5 + ["words", "part", "weighted", "words", "numbers", "part"]
    proposals = [{"rank": r, "name": f"c{r}", "kind": k} for r, k in enumerate(kinds, start=1)]
    proposals.append({"rank": 12, "name": "info numbers: c12", "kind": "words"})
    chosen = [p["rank"] for p in spanning_choice(proposals, 8)]
    assert chosen == [1, 6, 7, 10, 12, 2, 9, 11]  # each family's first (1, 6, 7, 10, 12), then seconds by rank
    assert [p["rank"] for p in spanning_choice(proposals, 3)] == [1, 6, 7]
    assert len(spanning_choice(proposals[:5], 8)) == 5  # one family, fewer than keep: all of them


def test_a_refined_sum_of_parts_gets_a_row_of_its_own() -> None:
    part = {"template": {"format": "{x:.1f}", "quantities": {"x": "obs[0]"}}}
    assert refined_label({"goal": "g"}) == "refined"
    assert (
        refined_label({"reward_parts": [{**part, "weight": 0.9}, {**part, "weight": 0.1}]}) == "refined, weighted parts"
    )
    assert refined_label({"reward_parts": [{**part, "weight": 0.5}, {**part, "weight": 0.5}]}) == "refined, equal parts"
    chosen_otherwise = RefineSettings(rounds=1, seeds=2, halving="sync")
    assert refined_label({"goal": "g"}, chosen_otherwise) == "refined, 2 seeds a trial, synchronous halving"


def test_synchronous_halving_promotes_the_better_half_of_a_whole_rung(tmp_path: Path, embedder_url: str) -> None:
    """`--halving sync`: every rung-0 trial is scored before any trial of rung 1 starts, and the two of the four
    with the best rung-0 fitness (not the first two queued) go on to the full budget, from their rung-0 runs."""
    out = tmp_path / "sync"
    _propose(out, embedder_url, "--refine", "1", "--parallel", "2", "--halving", "sync")
    study = round_study(open_storage(str(out / "trials.journal")), 0, _settings())
    trials = [t for t in study.get_trials(deepcopy=False) if t.state.name == "COMPLETE"]
    first, second = ([t for t in trials if t.params["rung"] == rung] for rung in (0, 1))
    assert len(first) == 4 and len(second) == 2
    assert min(t.datetime_start for t in second) >= max(t.datetime_complete for t in first)
    by_fitness = sorted(first, key=lambda t: (-t.value, t.params["rank"]))
    assert {t.params["rank"] for t in second} == {t.params["rank"] for t in by_fitness[:2]}
    for trial in second:  # went on training the rung-0 run folder, to twice its steps
        before = next(t for t in first if t.params["rank"] == trial.params["rank"])
        assert trial.user_attrs["runs"] == before.user_attrs["runs"] and list(trial.intermediate_values) == [2048]
    record = json.loads((out / "refine.json").read_text())
    states = {t["rank"]: (t["state"], t["steps"]) for t in record["trials"]}
    assert states == {t.params["rank"]: ("COMPLETE", 2048) if t in by_fitness[:2] else ("PRUNED", 1024) for t in first}
    assert record["winner"]["fitness"] == max(t.value for t in second)


def test_the_better_half_of_a_rung_does_not_depend_on_the_order_it_was_scored_in() -> None:
    from linguafluid.trainer.prompts.halving import promoted

    scored = {7: -20.0, 1: -50.0, 4: -10.0, 2: -20.0, 9: -30.0}
    assert promoted(scored) == promoted(dict(reversed(scored.items()))) == [2, 4]  # a tie: the better proxy rank
    assert promoted({3: 1.0}) == [3]  # one candidate goes on alone
