"""`--halving sync`: successive halving in which no trial goes on before every trial of its rung is scored.

Under asynchronous successive halving (Optuna's pruner, the default) a trial is promoted as soon as its fitness is
in the better half of those scored at its rung so far: the first trials queued are compared with few others and go
furthest. Where early fitness ranks unlike late fitness (measured on controlgym's Burgers: the first trial's fitness
fell from -156 to -246 while it was promoted, and every later trial was pruned against its early -156), the order of
the queue decides. Here a rung is a set of trials, one per candidate still in: each trains its candidate from the
last rung's run folders to the rung's steps and is scored, and only once all of them are scored does the better half
(`promoted`; ties: the better proxy rank) go on to the next rung. The order of the queue changes nothing.

The engine is the same: the trials are Optuna's, queued (`enqueue_trial` with the candidate's `rank` and the
`rung`; the first rung's ranks are the round's "queued" ones), taken by `--parallel` processes from one storage,
and a stopped run resumes from it (a rung's trials are queued once). What it costs: a rung's processes wait for its
slowest trial.
"""

from __future__ import annotations

from typing import Any

from optuna.trial import TrialState


def promoted(fitness_by_rank: dict[int, float]) -> list[int]:
    """The ranks that go on: the better half of a rung's candidates by fitness (at least one), ties to the better
    (lower) proxy rank; in rank order."""
    best_first = sorted(fitness_by_rank, key=lambda rank: (-fitness_by_rank[rank], rank))
    return sorted(best_first[: max(1, len(best_first) // 2)])


def rung_trials(study: Any, rung: int, states: tuple[TrialState, ...] | None = (TrialState.COMPLETE,)) -> list[Any]:
    """The trials of `rung` (the `rung` parameter, or the queued one while a trial waits) in those states (None:
    in any)."""
    return [t for t in study.get_trials(deepcopy=False, states=states) if _params(t).get("rung") == rung]


def queue_rung(study: Any, rung: int, ranks: list[int]) -> list[int]:
    """Queues one trial per rank at `rung`, except for ranks queued there already (a resumed run); the ranks
    queued now."""
    there = {_params(t)["rank"] for t in rung_trials(study, rung, states=None)}
    added = [rank for rank in ranks if rank not in there]
    for rank in added:
        study.enqueue_trial({"rank": rank, "rung": rung})
    return added


def next_rung_ranks(study: Any, rung: int) -> list[int]:
    """The ranks that go on from `rung`: the better half of its scored trials."""
    return promoted({int(t.params["rank"]): float(t.value) for t in rung_trials(study, rung)})


def earlier_runs(study: Any, rank: int, rung: int) -> list[str] | None:
    """The run folders (one per training seed) of `rank`'s trial at `rung - 1`, which the trial at `rung` goes on
    training; None at rung 0."""
    if rung == 0:
        return None
    done = [t for t in rung_trials(study, rung - 1) if t.params["rank"] == rank]
    if not done:
        raise RuntimeError(f"rank {rank} was not trained at rung {rung - 1}, so it cannot go on at rung {rung}")
    return list(done[-1].user_attrs["runs"])


def _params(trial: Any) -> dict[str, Any]:
    """A trial's parameters, or while it waits in the queue the ones queued for it."""
    return trial.params or trial.system_attrs.get("fixed_params", {})
