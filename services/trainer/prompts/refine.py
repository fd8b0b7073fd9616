"""`prompts propose --refine ROUNDS`: reward specs chosen by what short training shows, not by the proxy's ranking.

Round 0 is the proposals `propose` makes today. Each round trains `keep` candidates not trained in an earlier
round, the best-ranked of each family of what they read first (`spanning_choice`), on `seeds` training seeds each
(one by default; in-process envs), as trials on Optuna (`trials`: successive halving, fitness on held seeds). The
next round proposes again with the states of the best policies so far joining the rollouts (`--policy`): its
ladders are placed, and its candidates judged, where trained policies go. The winner is the trial of highest
fitness among those trained to the full budget, over every round, written as `config.yaml` as `propose` writes it;
`report.md` holds each round's table and `plots/fitness-by-round.png` the fitness of each.

Files, in the output folder: round-N/ (that round's proposals, every candidate's config, the trials' run folders),
trials.journal (the engine's storage, unless `--storage` names another), refine.json, report.md, config.yaml.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import yaml
from linguafluid.trainer.config import ConfigError, load_config
from linguafluid.trainer.prompts.info_numbers import PREFIX as INFO_PREFIX
from linguafluid.trainer.prompts.proposal_files import proposals_summary, write_proposals
from linguafluid.trainer.prompts.propose import ProposalRun
from linguafluid.trainer.prompts.trial_results import TrialResult, best_trials, round_results
from linguafluid.trainer.prompts.trials import (
    FITNESS_SEEDS,
    RefineSettings,
    default_budget,
    open_storage,
    retry_stale_trials,
    round_study,
    run_round_trials,
)
from linguafluid.trainer.records import write_json

REFINED_LABEL = "refined"
HALVING_WORDS = {
    "async": "successive halving, asynchronous: of those scored at that rung so far",
    "sync": "successive halving, synchronous: of the whole rung, once it is scored",
}
POLICIES_PER_ROUND = 2  # the best policies so far whose states join the next round's rollouts


@dataclass
class RefineRun:
    env_id: str
    goal: str
    settings: RefineSettings
    termination: str | None
    results: list[TrialResult]  # every round's trained candidates
    winner: TrialResult
    order: list[dict[str, Any]]  # every candidate, best first (`final_order`)

    @property
    def rounds(self) -> list[list[TrialResult]]:
        return [[r for r in self.results if r.round == i] for i in range(self.settings.rounds)]


def refine(
    propose_round: Callable[[list[Path]], ProposalRun],
    out: Path,
    settings: RefineSettings,
    *,
    imports: list[str],
    env_kwargs: dict[str, Any],
    embedder_url: str | None,
) -> RefineRun:
    """Every round of the refinement, resumed from what `out` and the storage hold; `propose_round(policies)`:
    the proposals for one round, with those run folders' states joining the rollouts."""
    settings.check()
    out.mkdir(parents=True, exist_ok=True)
    storage_url = settings.storage or str(out / "trials.journal")
    storage = open_storage(storage_url)
    results: list[TrialResult] = []
    summary: dict[str, Any] = {}
    for index in range(settings.rounds):
        round_dir = out / f"round-{index}"
        if (round_dir / "proposals.json").is_file():  # proposed before this run stopped: the same candidates
            summary = json.loads((round_dir / "proposals.json").read_text())
        else:
            best = best_trials(results, settings.full_budget) if results else []
            policies = [Path(r.run) for r in best[:POLICIES_PER_ROUND] if r.run]
            proposed = propose_round(policies)
            write_proposals(round_dir, proposed, imports, env_kwargs, every=True)
            summary = proposals_summary(proposed)
        if settings.budget is None:  # a 32nd of the env's training budget (RL-Zoo's), resolved the same on resume
            timesteps = load_config(round_dir / "configs" / "rank-01.yaml").timesteps
            settings = replace(settings, budget=default_budget(timesteps))
            print(f"budget: {settings.budget} steps a first rung, up to {settings.full_budget}", flush=True)
        study = round_study(storage, index, settings)
        _same_settings(study, settings, storage_url)
        if "queued" not in study.user_attrs:
            trained = {r.spec_id for r in results}
            chosen = spanning_choice([c for c in summary["proposals"] if c["id"] not in trained], settings.keep)
            if settings.halving == "async":  # (sync: run_round_trials queues each rung, the first from "queued")
                for candidate in chosen:
                    study.enqueue_trial({"rank": candidate["rank"]})
            study.set_user_attr("queued", [c["rank"] for c in chosen])
            print(f"round {index}: training {len(chosen)} candidates (ranks {[c['rank'] for c in chosen]})", flush=True)
        elif "://" not in storage_url and (retried := retry_stale_trials(study)):
            print(f"round {index}: {retried} trials left running by a stopped run, tried again", flush=True)
        run_round_trials(storage_url, index, round_dir, settings, embedder_url)
        results += round_results(study, index, summary["proposals"])
    results = [replace(r, run=_relative(r.run, out)) for r in results]  # the folder moves with its runs
    best = best_trials(results, settings.full_budget)
    if not best:
        raise ConfigError(f"no candidate was trained to the full budget ({settings.full_budget} steps): see {out}")
    order = final_order(results, summary["proposals"], settings.rounds - 1)
    run = RefineRun(summary["env_id"], summary["goal"], settings, summary["termination"], results, best[0], order)
    write_refined(out, run)
    return run


def family(candidate: dict[str, Any]) -> str:
    """What a proposal reads, as `spanning_choice` tells candidates apart: its kind, and whether it reads the info's
    unnamed numbers."""
    return ("info numbers, " if candidate["name"].startswith(INFO_PREFIX) else "") + candidate.get("kind", "words")


def spanning_choice(proposals: list[dict[str, Any]], keep: int) -> list[dict[str, Any]]:
    """`keep` of the ranked proposals, spanning what they read: the best-ranked of each family first (weighted parts,
    one sentence of words, plain numbers, one quantity alone, the info's numbers), then each family's second, and
    so on, in that order (by rank within each tier): the trials run in it, and under asynchronous successive
    halving the first trials go furthest, so they are each family's best. The proxy ranks within a family well
    enough; between families (a weighted sum fitted to the proxy on random play against a sentence of both
    quantities) it is what training must decide."""
    by_family: dict[str, list[dict[str, Any]]] = {}
    for proposal in sorted(proposals, key=lambda p: p["rank"]):
        by_family.setdefault(family(proposal), []).append(proposal)
    chosen: list[dict[str, Any]] = []
    depth = 0
    while len(chosen) < keep and any(len(members) > depth for members in by_family.values()):
        tier = [members[depth] for members in by_family.values() if len(members) > depth]
        chosen += sorted(tier, key=lambda p: p["rank"])[: keep - len(chosen)]
        depth += 1
    return chosen


TRIAL_SETTINGS = (
    "budget",
    "rungs",
    "seed",
    "seeds",
    "episodes",
    "halving",
)  # what a round's trials were trained and scored with


def _same_settings(study: Any, settings: RefineSettings, storage: str) -> None:
    """The round's trials keep the settings they began with: a resumed run that asks for others is one line."""
    asked = {name: getattr(settings, name) for name in TRIAL_SETTINGS}
    kept = study.user_attrs.get("settings")
    if kept is None:
        study.set_user_attr("settings", asked)
    elif (kept := {"halving": "async", **kept}) != asked:  # (a storage from before --halving: its trials were async)
        changed = ", ".join(f"--{k} {kept[k]} (not {asked[k]})" for k in TRIAL_SETTINGS if kept[k] != asked[k])
        raise ConfigError(f"{storage} holds trials trained with {changed}: resume with those, or give a new --out")


def _relative(run: str | None, out: Path) -> str | None:
    """A trial's run folder as a path from the output folder, where it lies below it."""
    if run is None:
        return None
    try:
        return str(Path(run).resolve().relative_to(out.resolve()))
    except ValueError:
        return run


def final_order(results: list[TrialResult], last: list[dict[str, Any]], last_round: int) -> list[dict[str, Any]]:
    """Every candidate, best first: the trained ones by the steps they earned, then by fitness; then those of the
    last round never trained, by the proxy's rank (they were proposed on the trained policies' states)."""
    trained = sorted(results, key=lambda r: (-r.steps, -(r.fitness if r.fitness is not None else -math.inf), r.rank))
    order = [
        {"spec_id": r.spec_id, "round": r.round, "rank": r.rank, "name": r.name, "by": "training"} for r in trained
    ]
    seen = {r.spec_id for r in results}
    for candidate in last:
        if candidate["id"] not in seen:
            seen.add(candidate["id"])
            order.append(
                {"spec_id": candidate["id"], "round": last_round, "rank": candidate["rank"], "name": candidate["name"],
                 "by": "proxy"}
            )  # fmt: skip
    return order


def refined_label(config: dict[str, Any], settings: RefineSettings | None = None) -> str:
    """The results table's row of a refined winner (not round N's "proposal #K"): a sum of parts in a row of its own,
    weighted by a fit or equally, and so is a winner chosen on several training seeds a trial or by synchronous
    halving (another choice of the same task's candidates)."""
    words = [REFINED_LABEL]
    if parts := config.get("reward_parts"):
        words.append(f"{'equal' if len({part['weight'] for part in parts}) == 1 else 'weighted'} parts")
    if settings is not None and settings.seeds > 1:
        words.append(f"{settings.seeds} seeds a trial")
    if settings is not None and settings.halving == "sync":
        words.append("synchronous halving")
    return ", ".join(words)


def write_refined(out: Path, run: RefineRun) -> None:
    """The winner's config as out/config.yaml, refine.json, report.md and the plot of fitness by round."""
    winner = run.winner
    config = yaml.safe_load((out / f"round-{winner.round}" / "configs" / f"rank-{winner.rank:02d}.yaml").read_text())
    config["label"] = refined_label(config, run.settings)
    header = (
        f"# Refined by `linguafluid prompts propose --refine {run.settings.rounds}` for {run.env_id}: round "
        f"{winner.round}'s rank {winner.rank} ({winner.name}),\n# fitness {winner.fitness:.4g} after "
        f"{winner.steps} training steps, the best of {len(run.results)} trained candidates.\n"
    )
    (out / "config.yaml").write_text(header + yaml.safe_dump(config, sort_keys=False, width=120))
    write_json(
        out / "refine.json",
        {
            "env_id": run.env_id,
            "goal": run.goal,
            "termination": run.termination,
            "fitness": "mean return",
            "settings": asdict(run.settings),
            "winner": asdict(winner),
            "order": run.order,
            "trials": [asdict(r) for r in run.results],
        },
    )
    (out / "report.md").write_text(refine_markdown(run))
    plot_fitness_by_round(run, out / "plots" / "fitness-by-round.png")


def refine_markdown(run: RefineRun) -> str:
    s = run.settings
    lines = [
        f"# Refined proposals for {run.env_id}",
        "",
        f'Goal: "{run.goal}". {s.rounds} rounds of at most {s.keep} candidates, each trained {s.first_budget} steps, '
        f"then twice as many while in the better half ({HALVING_WORDS[s.halving]}), up to {s.full_budget}; "
        f"fitness: the mean return over {s.episodes} held seeds from {FITNESS_SEEDS:,} (seeds neither training nor "
        f"`evaluate` uses){f', averaged over {s.seeds} training seeds' if s.seeds > 1 else ''}.",
        "",
    ]
    for index, results in enumerate(run.rounds):
        lines += [
            f"## Round {index}",
            "",
            "| proxy rank | candidate | steps | fitness | episodes ended early | tau on its policy's states | state |",
            "|---|---|---|---|---|---|---|",
        ]
        for r in results:
            fitness = "n/a" if r.fitness is None else f"{r.fitness:.4g}"
            tau = "n/a" if r.tau is None else f"{r.tau:.2f}"
            ended = "n/a" if r.success is None else f"{r.success:.0%}"
            lines.append(f"| {r.rank} | {r.name} | {r.steps} | {fitness} | {ended} | {tau} | {r.state.lower()} |")
        lines.append("")
    w = run.winner
    lines += [
        f"Winner: round {w.round}'s rank {w.rank}, {w.name} (spec {w.spec_id}): fitness {w.fitness:.4g} after "
        f"{w.steps} steps. Its config: config.yaml; its run: {w.run} (below this folder).",
    ]
    return "\n".join(lines) + "\n"


def plot_fitness_by_round(run: RefineRun, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path.parent.mkdir(parents=True, exist_ok=True)
    figure, axes = plt.subplots(figsize=(6, 4))
    best_so_far, best = [], float("-inf")
    for index, results in enumerate(run.rounds):
        full = [r.fitness for r in results if r.steps >= run.settings.full_budget and r.fitness is not None]
        stopped = [r.fitness for r in results if r.steps < run.settings.full_budget and r.fitness is not None]
        axes.scatter([index] * len(full), full, color="tab:blue", label="full budget" if index == 0 else None)
        axes.scatter(
            [index] * len(stopped), stopped, color="tab:gray", marker="x", label="pruned early" if index == 0 else None
        )
        best = max([best, *full])
        best_so_far.append(best)
    axes.plot(range(len(best_so_far)), best_so_far, color="tab:orange", label="best so far")
    axes.set_xlabel("round")
    axes.set_ylabel("mean return (held seeds)")
    axes.set_xticks(range(run.settings.rounds))
    axes.set_title(f"{run.env_id}: fitness of the trained candidates")
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)
