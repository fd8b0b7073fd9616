"""The trials of a refinement round as results: one per candidate, read back from the engine's storage (the
candidate's trials: one, or under `--halving sync` one per rung it reached), and the best of them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class TrialResult:
    """One trained candidate, as the storage holds it."""

    round: int
    number: int  # the trial's number in its round's study
    rank: int  # the candidate's rank in its round's proposals
    name: str
    spec_id: str
    state: str  # COMPLETE (trained to the full budget), PRUNED (stopped at a lower rung), FAIL, RUNNING
    steps: int  # the steps it was trained for
    fitness: float | None  # at `steps`
    success: float | None  # the share of the held episodes the env ended early (on success, where it ends so)
    tau: float | None  # Kendall tau of its reward against the env's on its own policy's held rollouts
    run: str | None  # its run folder
    fitness_by_steps: dict[int, float]


def round_results(study: Any, round_index: int, candidates: list[dict[str, Any]]) -> list[TrialResult]:
    """The round's trained candidates, from the storage (surplus trials left out, failed ones tried again too): one
    result per candidate, over its trials (one, or under `--halving sync` one per rung it reached)."""
    trials = [t for t in study.get_trials(deepcopy=False) if not t.user_attrs.get("surplus") and "rank" in t.params]
    by_rank: dict[int, list[Any]] = {}
    for trial in trials:  # in number order
        by_rank.setdefault(int(trial.params["rank"]), []).append(trial)
    last_rung = int(study.user_attrs.get("settings", {}).get("rungs", 1)) - 1  # (what the round's trials go to)
    results = []
    for rank, tried in sorted(by_rank.items()):
        kept = [t for t in tried if t.state.name != "FAIL"] or tried[-1:]  # a failed trial tried again: its retry
        by_steps = {int(step): float(value) for t in kept for step, value in t.intermediate_values.items()}
        steps = max(by_steps, default=0)
        last = max(kept, key=lambda t: max(t.intermediate_values, default=-1))  # the trial that trained furthest
        state = tried[-1].state.name
        if "rung" in last.params and state == "COMPLETE" and last.params["rung"] < last_rung:
            state = "PRUNED"  # stopped by synchronous halving at a lower rung
        candidate = candidates[rank - 1]
        results.append(
            TrialResult(
                round=round_index,
                number=last.number,
                rank=rank,
                name=candidate["name"],
                spec_id=candidate["id"],
                state=state,
                steps=steps,
                fitness=by_steps.get(steps),
                success=last.user_attrs.get(f"success_{steps}"),
                tau=last.user_attrs.get(f"tau_{steps}"),
                run=last.user_attrs.get("run"),
                fitness_by_steps=by_steps,
            )
        )
    return results


def best_trials(results: list[TrialResult], full_budget: int) -> list[TrialResult]:
    """The trials trained to the full budget, best fitness first (ties: the better proxy rank)."""
    full = [r for r in results if r.steps >= full_budget and r.fitness is not None]
    return sorted(full, key=lambda r: (-(r.fitness or 0.0), r.round, r.rank))
