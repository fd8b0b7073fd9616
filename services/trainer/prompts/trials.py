"""The trials of `prompts propose --refine` on Optuna: a study per round in one storage, the successive-halving
pruner, the trial that trains one candidate rung by rung, and the processes that take a round's trials.

Each round's candidates are queued as trials (`enqueue_trial`, the candidate's rank as the trial's one parameter).
Every trial trains `budget` steps, is scored, and goes on to twice the steps only while Optuna's successive-halving
pruner (asynchronous successive halving, as in Hyperband/ASHA) keeps it: its fitness is in the better half of the
trials scored at that rung. The last rung is `budget * 2**(rungs - 1)`. Under `--halving sync` a trial is one rung
of one candidate, and a rung's better half is queued only once the rung is scored (`halving.py`).

A trial's fitness is the env's own mean return on held seeds no training used (`FITNESS_SEEDS`), averaged over the
trial's `seeds` training seeds (one by default; on Acrobot one seed's spread hid every difference between the
candidates). Where the env ends on success the share of episodes that reach it is recorded beside it, but it does
not rank: trained Acrobot policies all reach the bar, and only the return (fewer steps) tells them apart, while
MountainCarContinuous's return pays 100 at the flag and so ranks reaching it first anyway.

The engine keeps the state: a journal file in the output folder by default (`optuna.storages.JournalStorage`), or
an RDB URL (`sqlite:///...`, `postgresql://...`) that processes on several machines share, each running the same
command. `--parallel N` runs N processes on this machine, each taking the round's waiting trials in turn. A journal
file's trials left running by a stopped run are tried again when it starts again (one machine's file: nothing else
runs them); an RDB's, once their heartbeat stops (Optuna's `RetryFailedTrialCallback`).
"""

from __future__ import annotations

import logging
import math
import multiprocessing
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

FITNESS_SEEDS = 50_000  # the fitness episodes' first seed: neither training's (0..) nor evaluate's (10_000..)
HEARTBEAT_S = 60  # an RDB storage's trial heartbeat: a trial silent for GRACE_S is failed and tried again
GRACE_S = 300


@dataclass(frozen=True)
class RefineSettings:
    rounds: int
    budget: int | None = None  # the first rung's training steps; None: `default_budget` of the env's config
    rungs: int = 3  # budget, 2x budget, 4x budget
    keep: int = 8  # candidates trained per round
    parallel: int = 1  # trial processes on this machine
    episodes: int = 10  # held seeds per fitness
    seed: int = 0  # the first training seed of every trial
    seeds: int = 1  # training seeds per trial (seed, seed + 1, ...): its fitness is their mean
    storage: str | None = None  # None: a journal file in the output folder
    # "async": Optuna's pruner promotes a trial once it is in the better half of those scored so far at its rung;
    # "sync": a rung's trials are all scored before the better half goes on (`halving`), whatever their order
    halving: Literal["async", "sync"] = "async"

    @property
    def first_budget(self) -> int:
        if self.budget is None:
            raise ValueError("the budget is set from the env's config once round 0 is proposed (default_budget)")
        return self.budget

    @property
    def full_budget(self) -> int:
        return self.first_budget * 2 ** (self.rungs - 1)

    def check(self) -> None:
        """One line naming what is out of range, before any work."""
        for name in ("rounds", "budget", "rungs", "keep", "parallel", "episodes", "seeds"):
            value = getattr(self, name)
            if value is not None and value < 1:
                raise ValueError(f"--{name} must be at least 1, not {value}")
        if self.halving not in ("async", "sync"):
            raise ValueError(f"--halving is async or sync, not {self.halving!r}")


MIN_BUDGET = 8192


def default_budget(timesteps: int) -> int:
    """The first rung's steps for an env whose full training budget is `timesteps` (RL-Zoo's, where it has the
    id): a 32nd of it, so the last of 3 rungs trains an 8th, and at least MIN_BUDGET."""
    return max(MIN_BUDGET, timesteps // 32)


def open_storage(url: str) -> Any:
    """The engine's storage: a journal file (a path), or an RDB (a URL with ://) with heartbeats."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)  # its per-trial lines: this package prints its own
    if "://" in url:
        return optuna.storages.RDBStorage(
            url,
            heartbeat_interval=HEARTBEAT_S,
            grace_period=GRACE_S,
            failed_trial_callback=optuna.storages.RetryFailedTrialCallback(max_retry=2),
        )
    from optuna.storages.journal import JournalFileBackend

    return optuna.storages.JournalStorage(JournalFileBackend(url))


def round_study(storage: Any, round_index: int, settings: RefineSettings) -> Any:
    import optuna

    pruner = optuna.pruners.SuccessiveHalvingPruner(min_resource=settings.first_budget, reduction_factor=2)
    return optuna.create_study(
        storage=storage,
        study_name=f"round-{round_index}",
        direction="maximize",
        pruner=pruner,
        load_if_exists=True,
    )


def retry_stale_trials(study: Any) -> int:
    """A journal file's trials left running by a stopped run: failed, and their candidates queued again."""
    from optuna.trial import TrialState

    stale = study.get_trials(deepcopy=False, states=(TrialState.RUNNING,))
    for trial in stale:
        study.tell(trial.number, state=TrialState.FAIL)
        study.enqueue_trial(trial.system_attrs.get("fixed_params", trial.params))
    return len(stale)


def system_attrs(study: Any, number: int) -> dict[str, Any]:
    """The system attributes of trial `number`: `fixed_params` where it came from the queue (the running `Trial`
    does not show them)."""
    return study.get_trials(deepcopy=False)[number].system_attrs


def fitness_of(result: dict[str, Any]) -> float:
    """The env's own metric of an evaluation (`evaluate`'s result): its mean return."""
    return float(result["physical_return_mean"])


def success_share(result: dict[str, Any]) -> float:
    """The share of an evaluation's episodes that the env ended before its time limit."""
    return float(sum(result["terminated"]) / len(result["terminated"]))


def train_trial(
    trial: Any, round_dir: Path, settings: RefineSettings, embedder_url: str | None, study: Any = None
) -> float:
    """One candidate (the trial's `rank`) trained rung by rung; its fitness reported at each, pruned where the
    pruner says so (optuna.TrialPruned). Under `--halving sync` a trial is one rung (its `rung`), going on from the
    candidate's run folders of the rung before (looked up in `study`)."""
    import optuna
    from linguafluid.trainer.config import load_config
    from linguafluid.trainer.evaluate import evaluate
    from linguafluid.trainer.options import TrainOptions
    from linguafluid.trainer.train import train

    rank = trial.suggest_int("rank", 1, 10_000)
    config = load_config(round_dir / "configs" / f"rank-{rank:02d}.yaml")
    trial.set_user_attr("pid", os.getpid())
    runs: list[Path | None] = [None] * settings.seeds  # each seed's run folder, resumed rung by rung
    rungs: list[int] = list(range(settings.rungs))
    if settings.halving == "sync":
        from linguafluid.trainer.prompts.halving import earlier_runs

        rungs = [trial.suggest_int("rung", 0, settings.rungs - 1)]
        runs = [Path(run) for run in earlier_runs(study, rank, rungs[0]) or []] or runs
    fitness = math.nan
    for rung in rungs:
        steps = settings.first_budget * 2**rung
        results = []
        for index in range(settings.seeds):
            options = TrainOptions(
                config=config if runs[index] is None else None,
                local=True,
                timesteps=steps,
                seed=settings.seed + index,
                runs_dir=round_dir / "runs",
                resume=runs[index],
                checkpoint_every=10**12,  # no checkpoints: a rung resumes from the last one's model.zip
                progress_bar=False,
                embedder_url=embedder_url,
            )
            run = runs[index] = train(options)
            results.append(
                evaluate(
                    run,
                    episodes=settings.episodes,
                    embedder_url=embedder_url,
                    seed_base=FITNESS_SEEDS,
                    baselines=False,  # the same zero- and random-action episodes at every rung: not a fitness
                    plots=False,
                )
            )
        trial.set_user_attr("run", str(runs[0]))  # the first seed's policy: its states seed the next round
        trial.set_user_attr("runs", [str(run) for run in runs])
        fitness = float(np.mean([fitness_of(result) for result in results]))
        taus = [r["kendall_tau_mean"] for r in results if r["kendall_tau_mean"] is not None]
        tau = float(np.mean(taus)) if taus else None
        trial.set_user_attr(f"success_{steps}", float(np.mean([success_share(result) for result in results])))
        trial.set_user_attr(f"tau_{steps}", tau)
        print(
            f"{round_dir.name} · rank {rank} ({config.label}) · {steps} steps"
            f"{f' x {settings.seeds} seeds' if settings.seeds > 1 else ''} · "
            f"fitness {fitness:.3f} · tau on its policy's states {'n/a' if tau is None else f'{tau:.2f}'}",
            flush=True,
        )
        trial.report(fitness, steps)
        if settings.halving == "async" and rung + 1 < settings.rungs and trial.should_prune():
            raise optuna.TrialPruned()
    return fitness


def work_on_round(
    storage_url: str,
    round_index: int,
    round_dir: Path,
    settings: RefineSettings,
    embedder_url: str | None,
    threads: int | None = None,
) -> int:
    """Take the round's waiting trials one by one until none is left (one trial process); the trials it ran.
    `threads`: torch's threads in this process (None: as they are)."""
    if threads is not None:
        import torch

        torch.set_num_threads(threads)
    study = round_study(open_storage(storage_url), round_index, settings)
    trainer_log = logging.getLogger("linguafluid.trainer")
    level = trainer_log.level
    trainer_log.setLevel(logging.WARNING)  # a line a trial's rung, not a line a rollout
    try:
        return _take_trials(study, round_dir, settings, embedder_url)
    finally:
        trainer_log.setLevel(level)


def _take_trials(study: Any, round_dir: Path, settings: RefineSettings, embedder_url: str | None) -> int:
    import optuna
    from optuna.trial import TrialState

    ran = 0
    while study.get_trials(deepcopy=False, states=(TrialState.WAITING,)):
        trial = study.ask()
        if "fixed_params" not in system_attrs(study, trial.number):  # another process took the last waiting one
            trial.set_user_attr("surplus", True)
            study.tell(trial, state=TrialState.FAIL)
            break
        try:
            value = train_trial(trial, round_dir, settings, embedder_url, study)
        except optuna.TrialPruned:
            study.tell(trial, state=TrialState.PRUNED)
        except Exception:
            study.tell(trial, state=TrialState.FAIL)
            raise
        else:
            study.tell(trial, value)
        ran += 1
    return ran


def run_round_trials(
    storage_url: str,
    round_index: int,
    round_dir: Path,
    settings: RefineSettings,
    embedder_url: str | None,
) -> None:
    """The round's trials on `settings.parallel` processes of this machine (one: in this process); under `--halving
    sync`, rung by rung, each rung's better half queued once the rung is scored."""
    if settings.halving == "sync":
        from linguafluid.trainer.prompts.halving import next_rung_ranks, queue_rung

        study = round_study(open_storage(storage_url), round_index, settings)
        for rung in range(settings.rungs):
            ranks = list(study.user_attrs["queued"]) if rung == 0 else next_rung_ranks(study, rung - 1)
            if (queued := queue_rung(study, rung, ranks)) and rung > 0:
                print(f"{round_dir.name}: rung {rung}, ranks {queued} go on", flush=True)
            _run_trial_processes(storage_url, round_index, round_dir, settings, embedder_url)
        return
    _run_trial_processes(storage_url, round_index, round_dir, settings, embedder_url)


def _run_trial_processes(
    storage_url: str, round_index: int, round_dir: Path, settings: RefineSettings, embedder_url: str | None
) -> None:
    if settings.parallel == 1:
        work_on_round(storage_url, round_index, round_dir, settings, embedder_url)
        return
    arguments = (storage_url, round_index, round_dir, settings, embedder_url, 1)  # a core a process
    context = multiprocessing.get_context("spawn")  # a fresh interpreter each: no forked torch or HTTP state
    pool = context.Pool(settings.parallel)
    try:
        for done in [pool.apply_async(work_on_round, arguments) for _ in range(settings.parallel)]:
            done.get()
        pool.close()
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()
