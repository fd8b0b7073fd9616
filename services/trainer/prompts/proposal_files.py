"""What `prompts propose` writes: out/config.yaml (the winner as a config), out/report.md (the ranked table, what
the words and the quantities miss, which goal the winner uses), out/proposals.json and, with `--every`, each
candidate's config."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import yaml
from linguafluid.proto.rest import ProposalRecord
from linguafluid.spec.quantities import Quantity
from linguafluid.spec.weighted import goals_of, shift_of, spec_text
from linguafluid.trainer.config import config_of_spec
from linguafluid.trainer.prompts.propose import ProposalRun
from linguafluid.trainer.records import write_json


def candidate_config(run: ProposalRun, imports: list[str], env_kwargs: dict[str, Any], rank: int = 1) -> dict[str, Any]:
    """The candidate of rank `rank` (1: the winner) as a task config for `linguafluid train --config`: its spec as
    written, labelled "proposal #<rank>" for the results table (`config.config_of_spec`)."""
    spec = run.ranked[rank - 1].spec
    return config_of_spec(run.env_id, spec, imports=imports, env_kwargs=env_kwargs, label=f"proposal #{rank}")


def write_proposals(
    out: Path, run: ProposalRun, imports: list[str], env_kwargs: dict[str, Any], every: bool = False
) -> Path:
    """out/report.md (the ranked table), out/proposals.json (every candidate) and out/config.yaml (the winner);
    with `every`, each candidate's config too, as out/configs/rank-NN.yaml."""
    out.mkdir(parents=True, exist_ok=True)
    _write_config(out / "config.yaml", run, imports, env_kwargs, 1)
    if every:
        (out / "configs").mkdir(exist_ok=True)
        for position in range(1, len(run.ranked) + 1):
            _write_config(out / "configs" / f"rank-{position:02d}.yaml", run, imports, env_kwargs, position)
    write_json(out / "proposals.json", proposals_summary(run))
    (out / "report.md").write_text(report_markdown(run))
    return out


def _write_config(path: Path, run: ProposalRun, imports: list[str], env_kwargs: dict[str, Any], rank: int) -> None:
    candidate = run.ranked[rank - 1]
    verdict = candidate.verdict
    header = (
        f"# Proposed by `linguafluid prompts propose` for {run.env_id}: rank {rank} of {len(run.ranked)} candidates\n"
        f"# ({candidate.name}; verdict {verdict}).\n"
        f"# Train it: linguafluid train --config {path} --local\n"
    )
    config = candidate_config(run, imports, env_kwargs, rank)
    path.write_text(header + yaml.safe_dump(config, sort_keys=False, width=120))


def proposals_summary(run: ProposalRun) -> dict[str, Any]:
    return {
        "env_id": run.env_id,
        "goal": run.goal,
        "quantities": [q.__dict__ for q in run.quantities],
        "info_numbers": [q.__dict__ for q in run.info_numbers],
        "termination": run.termination,
        "termination_source": run.termination_source,
        "proxy": run.proxy,
        "terminations_seen": run.terminations_seen,
        "rollout_steps": run.rollout_steps,
        "state_sources": run.state_sources,
        "non_finite_states": run.non_finite_states,
        "judged_states": run.judged_states,
        "unexplained_by_quantities": run.unexplained_by_quantities,
        "seconds": run.seconds,
        "sentences_embedded": run.sentences_embedded,
        "proposals": [_record(c) for c in run.ranked],
    }


def _record(candidate: ProposalRecord) -> dict[str, Any]:
    """A candidate as proposals.json holds it: its spec without the fields it leaves unset."""
    return {**candidate.model_dump(), "spec": candidate.spec.model_dump(exclude_none=True)}


def report_markdown(run: ProposalRun) -> str:
    ending = {
        "failure": "on failure: no proposal scores below 0 (ending early must not pay)",
        "success": "on success: no proposal scores above 0 before success (waiting must not pay)",
        None: "never, as far as the rollouts show: no sign rule applies",
    }[run.termination]
    lines = [
        f"# Proposals for {run.env_id}",
        "",
        f'Goal: "{run.goal}". Quantities: {", ".join(_quantity_text(q) for q in run.quantities)}.'
        + (
            " Also proposed over the info's numbers that no quantity reads: "
            f'{", ".join(q.name for q in run.info_numbers)} (candidates named "info numbers: ...").'
            if run.info_numbers
            else ""
        ),
        f"{run.rollout_steps} rollout steps ({_sources_text(run.state_sources)}), {run.terminations_seen} of them "
        f"ending an episode early; termination {run.termination_source}: the env ends an episode {ending}.",
        f"{len(run.ranked)} candidates judged on {run.judged_states} states in {run.seconds:.0f} s "
        f"({run.sentences_embedded} distinct sentences), ranked against {run.proxy}.",
        *(
            [f"{run.non_finite_states} rollout states held a NaN or an infinity and were left out of judging."]
            if run.non_finite_states
            else []
        ),
        f"The quantities leave {run.unexplained_by_quantities:.0%} of the proxy reward's variance unexplained "
        "(a least-squares fit on each quantity and its square): what the env charges for beyond them, no words "
        "built on them can reward.",
        "",
        "| rank | candidate | verdict | tau-a | tau | rho | shift | distinct sentences | unexplained by the words |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for candidate in run.ranked:
        s = candidate.model_dump()
        tau_a, tau, rho = (_figure(s[key]) for key in ("kendall_tau_a", "kendall_tau", "spearman_rho"))
        lines.append(
            f"| {s['rank']} | {s['name']} | {s['verdict']} | {tau_a} | {tau} | {rho} | "
            f"{shift_of(candidate.spec):+g} | "
            f"{s['distinct_sentences']} | {s['unexplained_by_words']:.0%} |"
        )
    if np.ptp(run.physical) == 0:
        lines += [
            "",
            f"**The proxy ({run.proxy}) is the same for every judged state: nothing ranks the candidates.** Name "
            "quantities with targets, or give `--proxy EXPR`.",
        ]
    best = run.ranked[0]
    lines += ["", f"Winner: {best.name}: {spec_text(best.spec)}."]
    if best.reasons:
        lines += ["", "Its failed checks:", *(f"- {reason}" for reason in best.reasons)]
    lines += _goal_note(run)
    return "\n".join(lines) + "\n"


def _goal_note(run: ProposalRun) -> list[str]:
    """Why the winner's goal sentence is not the user's, where it is not: the best candidate with the user's goal
    and what the winner beat it on."""
    best = run.ranked[0]
    if goals_of(best.spec) == [run.goal]:
        return ["", "The winner keeps your goal sentence."]
    theirs = " and ".join(f'"{goal}"' for goal in goals_of(best.spec))
    yours = next((c for c in run.ranked if goals_of(c.spec) == [run.goal]), None)
    if yours is None:
        return ["", f"No candidate kept your goal sentence; the winner's is {theirs}."]
    return [
        "",
        f"The winner's goal is its own words ({theirs}), not yours: the best candidate with your goal, "
        f"{yours.name}, ranks {yours.rank} (verdict {yours.verdict}, tau-a {_figure(yours.kendall_tau_a)} against "
        f"the winner's {_figure(best.kendall_tau_a)}). `--every` writes it as configs/rank-{yours.rank:02d}.yaml.",
    ]


def _sources_text(sources: dict[str, int]) -> str:
    names = {"random": "random actions", "held": "held-random actions", "trained": "a trained policy"}
    return ", ".join(f"{count} by {names.get(policy, policy)}" for policy, count in sources.items())


def _figure(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.2f}"


def _quantity_text(quantity: Quantity) -> str:
    target = f" (target {quantity.target:g})" if quantity.target is not None else ""
    return f"{quantity.name} = {quantity.expression}{target}"
