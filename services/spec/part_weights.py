"""Weighted proposals: one ladder per quantity, each its own part, and the parts summed, with weights fitted to
the proxy and with equal weights.

Words alone cannot say that a flow's energy matters more than the actuators' effort: a sentence naming both gives
each the same say. Here every quantity's ladder is a spec of its own (a part: "The energy is near its target",
against its own goal and worst words), and the weights are a least-squares fit of the proxy (the env's own
reward) on the parts' rewards over the samples, with an intercept and nonnegative weights (a part that
the fit would charge for is left out), scaled to sum to 1 so the sum stays on the cosines' scale. What the fit
leaves, 1 - R^2, is the candidate's `unexplained_by_parts`: the share of the proxy no weighting of these words
can follow. The equal sum stands beside the fitted one: the fit knows only the samples (`weighted_candidates`).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from linguafluid.spec.candidate import Candidate
from linguafluid.spec.quantities import unexplained_by_groups
from linguafluid.spec.reward_spec import RewardSpec
from linguafluid.spec.weighted import PART_SEPARATOR, SpecPart, WeightedSpec, weighted_sum

WEIGHT_DIGITS = 4  # significant digits of a fitted weight: a spec a person can read and write again


@dataclass(frozen=True)
class PartGroup:
    """Candidates that are one ladder placement's parts, one quantity each (their indices among the candidates)."""

    name: str  # e.g. "5 words by quantiles, own goal"
    members: tuple[int, ...]
    quantities: tuple[str, ...]  # each member's quantity, in the same order


def fitted_weights(physical: np.ndarray, columns: np.ndarray) -> tuple[np.ndarray, float] | None:
    """(weights summing to 1, 1 - R^2) of the best least-squares fit of `physical` on an intercept and the columns
    with nonnegative weights, over every subset of columns (there are at most four); None where no fit gives two
    columns a positive weight (a single part is a plain candidate already)."""
    if np.ptp(physical) == 0:
        return None
    best: tuple[np.ndarray, float] | None = None
    count = columns.shape[1]
    for size in range(2, count + 1):
        for subset in itertools.combinations(range(count), size):
            coefficients, unexplained = _fit(physical, columns[:, subset])
            weights = coefficients[1:]
            if not np.all(weights > 0):
                continue
            if best is None or unexplained < best[1]:
                full = np.zeros(count)
                full[list(subset)] = weights / weights.sum()
                best = (full, unexplained)
    return best


def weighted_candidates(
    group: PartGroup, candidates: Sequence[Candidate], rewards: Sequence[np.ndarray], physical: np.ndarray
) -> list[tuple[Candidate, np.ndarray]]:
    """The group's parts summed as candidates, each with its rewards on the samples (the parts' own, unshifted,
    summed as the service sums them): weighted by the fit (where it keeps two parts or more), and weighted equally.
    The fit follows the proxy on the samples it was given; where those are random play it can miss what matters
    where a controller goes (on controlgym's Burgers it gave the effort a twentieth where training did best with a
    third to a half), so the equal sum stands beside it for refinement to try."""
    columns = np.column_stack([np.asarray(rewards[i], dtype=np.float64) for i in group.members])
    made = []
    fitted = fitted_weights(physical, columns)
    if fitted is not None:
        weights, unexplained = fitted
        made.append(_summed(group, candidates, rewards, physical, weights, unexplained, "weighted"))
    equal = np.full(len(group.members), 1.0 / len(group.members))
    made.append(_summed(group, candidates, rewards, physical, equal, _unexplained_by_sum(physical, columns), "equal"))
    return made


def _summed(
    group: PartGroup,
    candidates: Sequence[Candidate],
    rewards: Sequence[np.ndarray],
    physical: np.ndarray,
    weights: np.ndarray,
    unexplained: float,
    kind: str,
) -> tuple[Candidate, np.ndarray]:
    kept = [
        (float(f"{w:.{WEIGHT_DIGITS}g}"), i, q)
        for w, i, q in zip(weights, group.members, group.quantities, strict=True)
        if w > 0
    ]
    specs = {candidates[i].spec.id: i for _, i, _ in kept}
    parts = [SpecPart(weight=w, spec=_plain(candidates[i].spec)) for w, i, _ in kept]
    spec = WeightedSpec(parts=parts)  # canonical order: the parts sorted by their ids
    order = [specs[part.spec.id] for part in spec.parts]
    semantic = weighted_sum([part.weight for part in spec.parts], [rewards[i] for i in order])
    descriptions = [
        PART_SEPARATOR.join(texts) for texts in zip(*(candidates[i].descriptions for i in order), strict=True)
    ]
    named = ", ".join(f"{q} {w:g}" for w, _, q in kept) if kind == "weighted" else ", ".join(q for _, _, q in kept)
    title = f"weighted parts ({named})" if kind == "weighted" else f"equal parts ({named})"
    candidate = Candidate(
        f"{group.name}, {title}, contrast",
        spec,
        descriptions,
        unexplained_by_words=unexplained_by_groups(physical, descriptions),
        unexplained_by_parts=unexplained,
        kind=kind,
    )
    return candidate, semantic


def _unexplained_by_sum(physical: np.ndarray, columns: np.ndarray) -> float:
    """1 - R^2 of the proxy's least-squares fit on an intercept and the columns' plain sum."""
    return 0.0 if np.ptp(physical) == 0 else _fit(physical, columns.sum(axis=1, keepdims=True))[1]


def _fit(physical: np.ndarray, columns: np.ndarray) -> tuple[np.ndarray, float]:
    """(intercept and coefficients, 1 - R^2) of the least-squares fit of a proxy that varies on the columns. The
    proxy is divided by its largest magnitude first: R^2 and the coefficients' ratios do not change, and a PDE's
    returns would overflow squared."""
    physical = np.asarray(physical, dtype=np.float64)
    physical = physical / float(np.max(np.abs(physical)))
    design = np.column_stack([np.ones(len(physical)), columns])
    coefficients, *_ = np.linalg.lstsq(design, physical, rcond=None)
    total = float(np.sum((physical - physical.mean()) ** 2))
    return coefficients, float(np.clip(np.sum((physical - design @ coefficients) ** 2) / total, 0.0, 1.0))


def _plain(spec: object) -> RewardSpec:
    assert isinstance(spec, RewardSpec)
    return spec
