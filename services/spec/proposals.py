"""Proposals: reward specs written from named quantities alone, then judged and ranked, so that a template for a
new task is found rather than written.

From a goal sentence, quantities (`NAME=EXPR[@TARGET]`: an expression over `obs`/`info` in the template grammar,
and optionally the value it should reach) and sample states with the env's own (proxy) rewards:

1. **Ladders.** Each quantity becomes words: with a target, its distance to the target ("at its target", "near
   its target", ..., "very far from its target"); without one, its level ("very low" ... "very high").
   Granularities of 3, 5 and 7 words, each placed two ways over the sampled states: by quantiles (every word
   holds an equal share of the samples: resolution where random play goes) and by range (distance edges at (i/k)^2
   of the sampled distances' 95th percentile, so "at its target" means near in absolute terms however rarely
   random play gets there; level edges evenly between the 5th and 95th percentiles). And the plain number
   (`{value:.2f}`).
2. **Goals.** The user's goal sentence, and the template's own sentence of the best words (the target's words; for
   a level, the end the proxy reward prefers).
3. **Transforms.** Raw cosine; contrast with, and goal-baseline projection against, the sentence of the worst
   words (the baseline: what to leave).
4. **Parts.** With two quantities or more, each quantity's ladder alone is a candidate too (against each goal,
   contrasted with its worst words), and `rank` sums each placement's parts, with weights fitted to the proxy and
   with equal ones (`part_weights`): weighted specs, judged like the rest.
5. **Termination.** Where the env ends episodes on failure or on success, each candidate gets the smallest shift
   that passes the `quits` / `stalls` check (`judging.suggested_shift`), so no proposal pays for ending early or
   for waiting.
6. **Judging and ranking.** Every candidate goes through `judging.judge_samples`; `ok` verdicts first, then fewer
   failed checks, then Kendall's tau-a against the proxy reward (ties count against: a coarse ladder that orders
   its few levels rightly but cannot tell most states apart ranks below a finer one).

Beside each candidate: how much of the proxy reward's variance its words leave unexplained (the variance within
states that share a sentence, which no reward built on those words can tell apart), and for the proposal as a
whole, how much the quantities themselves leave (a least-squares fit of the proxy on each quantity and its square):
an env's reward that charges for what the quantities do not show (effort, an action cost) shows up there.

Pure numpy: the caller scores each candidate's distinct sentences (`Candidate.sentences`) through whatever embeds
them (the embedder's `/reward` over HTTP, or the service itself for `POST /v1/proposals`) and hands the rewards to
`rank`, which makes the weighted candidates from their parts' rewards.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from linguafluid.spec.candidate import Candidate
from linguafluid.spec.correlation import kendall_tau_a
from linguafluid.spec.judging import judge_samples, suggested_shift
from linguafluid.spec.part_weights import PartGroup, weighted_candidates
from linguafluid.spec.quantities import (
    FIELD_CHARS,
    ProposalError,
    Quantity,
    correlation_sign,
    ladder,
    quantity_values,
    unexplained_by_fit,
    unexplained_by_groups,
)
from linguafluid.spec.reward_spec import RewardSpec, TemplateSpec
from linguafluid.spec.transforms import TransformSpec
from linguafluid.spec.weighted import shifted

__all__ = ["GRANULARITIES", "PLACEMENTS", "Candidate", "ProposalSet", "build_candidates", "rank"]

GRANULARITIES = (3, 5, 7)
MAX_QUANTITIES = 4  # words for more than four quantities make long sentences and thousands of combinations
PROJECTION_ALPHA = 0.5
PLACEMENTS = ("quantiles", "range")  # how a ladder's edges are placed over the samples


@dataclass
class ProposalSet:
    """Every candidate for one task, and what is known about its samples."""

    goal: str
    quantities: list[Quantity]
    candidates: list[Candidate]
    unexplained_by_quantities: float
    termination: str | None
    physical: np.ndarray = field(repr=False)
    terminal: np.ndarray | None = field(repr=False, default=None)
    groups: list[PartGroup] = field(default_factory=list)  # the one-quantity parts that `rank` weights together


def _sentence(quantities: Sequence[Quantity], words: Sequence[str]) -> str:
    parts = [f"the {q.words} is {w}" for q, w in zip(quantities, words, strict=True)]
    text = ", ".join(parts[:-1]) + (" and " if len(parts) > 1 else "") + parts[-1]
    return text[0].upper() + text[1:]


def _format(quantities: Sequence[Quantity], fields: Sequence[str]) -> str:
    return _sentence(quantities, [f"{{{f}}}" for f in fields])


def _transforms(baseline: str) -> list[tuple[str, TransformSpec]]:
    return [
        ("raw", TransformSpec()),
        ("contrast", TransformSpec(kind="contrast", baseline=baseline)),
        ("projection", TransformSpec(kind="projection", baseline=baseline, alpha=PROJECTION_ALPHA)),
    ]


def build_candidates(
    goal: str,
    quantities: Sequence[Quantity],
    observations: np.ndarray,
    infos: Sequence[Mapping] | None,
    physical: np.ndarray,
    *,
    actions: np.ndarray | None = None,
    model: str | None = None,
    termination: str | None = None,
    terminal: np.ndarray | None = None,
) -> ProposalSet:
    """Every candidate spec for these quantities over these samples (not yet scored: see `rank`; `actions`: the
    one that reached each sample, where a quantity reads it)."""
    if not quantities:
        raise ProposalError("no quantities: name at least one (NAME=EXPR[@TARGET])")
    if len(quantities) > MAX_QUANTITIES:
        raise ProposalError(f"{len(quantities)} quantities, at most {MAX_QUANTITIES}")
    if len({q.field for q in quantities}) != len(quantities):
        raise ProposalError(f"quantity names must differ (in their first {FIELD_CHARS} characters)")
    observations = np.asarray(observations, dtype=np.float64)
    infos = list(infos) if infos is not None else [{} for _ in range(len(observations))]
    physical = np.asarray(physical, dtype=np.float64)
    if not (len(observations) == len(infos) == len(physical)) or len(physical) < 2:
        raise ProposalError(
            f"{len(observations)} observations, {len(infos)} infos and {len(physical)} physical rewards: "
            "give the same number, at least 2"
        )
    if actions is not None:
        actions = np.asarray(actions, dtype=np.float64).reshape(len(observations), -1)
    values = quantity_values(quantities, observations, infos, actions)
    constant = [q.name for q, column in zip(quantities, values.T, strict=True) if np.ptp(column) == 0]
    if constant:
        raise ProposalError(f"quantities {constant} take one value over every sample: no words can rank by them")
    candidates: list[Candidate] = []
    placed: list[tuple[str, list[Any]]] = []  # each ladder placement that every quantity has
    for words, placement in itertools.product(GRANULARITIES, PLACEMENTS):
        placements = [ladder(q, values[:, i], physical, words, placement) for i, q in enumerate(quantities)]
        ladders = [placed_ladder for placed_ladder in placements if placed_ladder is not None]
        if len(ladders) < len(placements):
            continue
        placed.append((f"{words} words by {placement}", ladders))
        fields = [f"{q.field}_words" for q in quantities]
        template = TemplateSpec.model_validate(
            {
                "format": _format(quantities, fields),
                "quantities": {f"{f}_value": ladder.expression for f, ladder in zip(fields, ladders, strict=True)},
                "labels": {
                    f: {"of": f"{f}_value", "edges": ladder.edges, "names": ladder.names}
                    for f, ladder in zip(fields, ladders, strict=True)
                },
            }
        )
        baseline = _sentence(quantities, [ladder.worst for ladder in ladders])
        own_goal = _sentence(quantities, [ladder.best for ladder in ladders])
        for goal_name, goal_text in (("goal", goal), ("own goal", own_goal)):
            for transform_name, transform in _transforms(baseline):
                if goal_text == baseline:
                    continue
                spec = RewardSpec(goal=goal_text, template=template, transform=transform, model=model)
                candidates.append(
                    _candidate(
                        f"{words} words by {placement}, {goal_name}, {transform_name}",
                        spec,
                        (observations, infos, actions),
                        physical,
                    )
                )
    numbers = [f"{q.field}_number" for q in quantities]
    numeric = TemplateSpec.model_validate(
        {
            "format": _format(quantities, [f"{f}:.2f" for f in numbers]),
            "quantities": {f: q.expression for f, q in zip(numbers, quantities, strict=True)},
        }
    )
    worst_numbers = _sentence(quantities, [_worst_number(values[:, i], q, physical) for i, q in enumerate(quantities)])
    for transform_name, transform in _transforms(worst_numbers):
        spec = RewardSpec(goal=goal, template=numeric, transform=transform, model=model)
        candidates.append(
            _candidate(f"numbers, goal, {transform_name}", spec, (observations, infos, actions), physical, "numbers")
        )
    groups: list[PartGroup] = []
    if len(quantities) > 1:
        for (stem, ladders), (goal_name, goal_text) in itertools.product(placed, (("goal", goal), ("own goal", None))):
            states = (observations, infos, actions)
            name = f"{stem}, {goal_name}"
            groups.append(_part_candidates(name, goal_text, quantities, ladders, candidates, states, physical, model))
    return ProposalSet(
        goal=goal,
        quantities=list(quantities),
        candidates=candidates,
        unexplained_by_quantities=unexplained_by_fit(physical, values),
        termination=termination,
        physical=physical,
        terminal=None if terminal is None else np.asarray(terminal, dtype=bool),
        groups=groups,
    )


def _part_candidates(
    name: str,
    goal: str | None,
    quantities: Sequence[Quantity],
    ladders: Sequence[Any],
    candidates: list[Candidate],
    states: tuple[np.ndarray, Sequence[Mapping], np.ndarray | None],
    physical: np.ndarray,
    model: str | None,
) -> PartGroup:
    """Each quantity's ladder alone, against `goal` (None: its own best words), contrasted with its worst words:
    appended to `candidates` (each is a candidate too: the quantity read alone) and grouped, for `rank` to weight
    together."""
    members = []
    for quantity, placed in zip(quantities, ladders, strict=True):
        field = f"{quantity.field}_words"
        template = TemplateSpec.model_validate(
            {
                "format": _format([quantity], [field]),
                "quantities": {f"{field}_value": placed.expression},
                "labels": {field: {"of": f"{field}_value", "edges": placed.edges, "names": placed.names}},
            }
        )
        worst = _sentence([quantity], [placed.worst])
        spec = RewardSpec(
            goal=goal or _sentence([quantity], [placed.best]),
            template=template,
            transform=TransformSpec(kind="contrast", baseline=worst),
            model=model,
        )
        candidates.append(_candidate(f"{name}, {quantity.name} alone, contrast", spec, states, physical, "part"))
        members.append(len(candidates) - 1)
    return PartGroup(name, tuple(members), tuple(q.name for q in quantities))


def _worst_number(values: np.ndarray, quantity: Quantity, physical: np.ndarray) -> str:
    """The sampled value farthest from the target (or at the end the proxy dislikes), as the numbers write it."""
    if quantity.target is not None:
        value = values[np.argmax(np.abs(values - quantity.target))]
    else:
        value = values.min() if correlation_sign(values, physical) >= 0 else values.max()
    return f"{value:.2f}"


def _candidate(
    name: str,
    spec: RewardSpec,
    states: tuple[np.ndarray, Sequence[Mapping], np.ndarray | None],
    physical: np.ndarray,
    kind: str = "words",
) -> Candidate:
    """A candidate spec with each sample's sentence (`states`: observations, infos, actions)."""
    descriptions = spec.template.build().describe_many(*states)
    unexplained = unexplained_by_groups(physical, descriptions)
    return Candidate(name, spec, descriptions, unexplained_by_words=unexplained, kind=kind)


def rank(proposals: ProposalSet, rewards: Sequence[np.ndarray]) -> list[Candidate]:
    """Judge each candidate on its rewards (one per sample, in `descriptions`' order, unshifted), shift it where
    the env's termination asks, and return them best first with `rank` set (1 = best). Each group of one-quantity
    parts also becomes a weighted candidate, its weights fitted to the proxy (`part_weights`), judged alike."""
    rewards = list(rewards)
    if len(rewards) != len(proposals.candidates):
        raise ValueError(f"{len(rewards)} rewards for {len(proposals.candidates)} candidates")
    for group in proposals.groups:
        for candidate, semantic in weighted_candidates(group, proposals.candidates, rewards, proposals.physical):
            proposals.candidates.append(candidate)
            rewards.append(semantic)
    proposals.groups = []  # weighted once: a second call ranks the same candidates
    for candidate, semantic in zip(proposals.candidates, rewards, strict=True):
        semantic = np.asarray(semantic, dtype=np.float64)
        shift = _rounded_out(suggested_shift(semantic, proposals.termination, proposals.terminal))
        if shift:
            candidate.spec = shifted(candidate.spec, shift)
            semantic = semantic + shift
        candidate.judgement = judge_samples(
            semantic, proposals.physical, termination=proposals.termination, terminal=proposals.terminal
        )
        candidate.tau_a = kendall_tau_a(semantic, proposals.physical)
    ordered = sorted(proposals.candidates, key=_order)
    for position, candidate in enumerate(ordered, start=1):
        candidate.rank = position
    return ordered


def _rounded_out(shift: float) -> float:
    """A shift to 4 decimals, rounded away from 0 so that it still passes the check it was made for."""
    scaled = shift * 1e4
    return (math.ceil(scaled) if shift > 0 else math.floor(scaled)) / 1e4


def _order(candidate: Candidate) -> tuple[bool, int, float]:
    judged = candidate.judgement
    assert judged is not None
    tau = candidate.tau_a if not math.isnan(candidate.tau_a) else -math.inf
    return judged.verdict != "ok", len(judged.reasons), -tau
