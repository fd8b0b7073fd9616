"""The lab's report: report.md, report.json and the figure, in the report folder."""

from __future__ import annotations

import math
from datetime import UTC, datetime
from pathlib import Path

from linguafluid.trainer.config import TaskConfig
from linguafluid.trainer.prompts.candidates import Candidate
from linguafluid.trainer.prompts.sampling import StateSample, policies_in
from linguafluid.trainer.records import write_json


def _fmt(value: float | None, digits: int = 3) -> str:
    return "n/a" if value is None or math.isnan(value) else f"{value:.{digits}f}"


def _termination_line(candidates: list[Candidate], samples: list[StateSample]) -> str:
    kind = candidates[0].termination if candidates else None
    ended = sum(s.terminated for s in samples)
    if kind is None:
        return f"No rollout episode ended before its time limit ({ended} terminal steps): no sign rule applies."
    rule = "below 0 anywhere quits" if kind == "failure" else "above 0 before success stalls"
    return f"The env ends episodes on {kind} ({ended} terminal steps): a reward {rule}."


def report_markdown(config: TaskConfig, candidates: list[Candidate], samples: list[StateSample]) -> str:
    sources = ", ".join(f"{sum(s.policy == p for s in samples)} {p}" for p in dict.fromkeys(s.policy for s in samples))
    lines = [
        f"# Prompt lab: {config.task}",
        "",
        f"{len(samples)} states ({sources}); physical metric: the env's reward.",
        _termination_line(candidates, samples),
        "",
        "| candidate | model | transform | verdict | tau box | tau rollouts | rest | near goal | "
        "rest above (physics) | margin (of physics') | far & high | sentences / 1e5 steps |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in candidates:
        a = c.attractor
        lines.append(
            f"| {c.spec.name} | {c.served_model} | {c.spec.reward_transform.kind} | **{c.verdict}** | "
            f"{_fmt(c.box_tau, 2)} | {_fmt(c.rollout_tau, 2)} | {_fmt(a.rest_reward if a else None)} | "
            f"{_fmt(a.neighbourhood_reward if a else None)} | "
            f"{f'{a.rest_percentile:.0%} ({a.rest_physical_percentile:.0%})' if a else 'n/a'} | "
            f"{f'{a.rest_margin:.0%} ({a.margin_ratio:.2f})' if a else 'n/a'} | "
            f"{f'{a.far_high_share:.0%}' if a else 'n/a'} | {c.sentences_per_1e5_steps:,.0f} |"
        )
    rollout_policies = policies_in(samples)
    if rollout_policies:
        lines += ["", "## Tau by rollout policy", "", "| candidate | " + " | ".join(rollout_policies) + " |"]
        lines.append("|---|" + "---|" * len(rollout_policies))
        for c in candidates:
            taus = " | ".join(_fmt(c.policy_tau.get(p, math.nan), 2) for p in rollout_policies)
            lines.append(f"| {c.spec.name} | {taus} |")
    lines += ["", "## Verdicts", ""]
    for c in candidates:
        lines.append(f"- **{c.spec.name}**: {c.verdict}" + (": " + "; ".join(c.reasons) if c.reasons else ""))
    usable = [c for c in candidates if c.verdict == "ok"]
    lines += ["", "## Recommendation", ""]
    if usable:
        best = max(usable, key=lambda c: c.box_tau if not math.isnan(c.box_tau) else -1.0)
        lines.append(f"`{best.spec.name}` passes every check with the best tau over the box ({_fmt(best.box_tau, 2)}).")
    else:
        lines.append("No candidate passes: rewrite the template or contrast it with the rest state before training.")
    return "\n".join(lines) + "\n"


def write_report(
    out: Path, config: TaskConfig, candidates: list[Candidate], samples: list[StateSample], *, plots: bool = True
) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    (out / "report.md").write_text(report_markdown(config, candidates, samples))
    record = {
        "task": config.task,
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "states": len(samples),
        "candidates": [c.summary() for c in candidates],
    }
    write_json(out / "report.json", record)
    if plots:
        from linguafluid.trainer.plots import plot_prompt_candidates, plot_prompt_profiles

        plot_prompt_candidates(candidates, out / "relationships.png")
        if any(c.profiles for c in candidates):
            plot_prompt_profiles(candidates, out / "profiles.png")
    return out
