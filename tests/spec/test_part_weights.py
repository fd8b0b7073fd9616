"""Weighted proposals (linguafluid.spec.part_weights): the fit finds the weights a proxy was made with, drops a
part it would charge for, says what it leaves unexplained, and `rank` turns each placement's one-quantity parts
into a weighted candidate whose rewards are the parts' own, weighted. Rewards are given here, so the logic is
checked exactly; the service scores weighted specs in tests/embedder/test_weighted_specs.py."""

from __future__ import annotations

import numpy as np
import pytest
from linguafluid.spec import RewardSpec, SpecPart, WeightedSpec
from linguafluid.spec.candidate import Candidate
from linguafluid.spec.part_weights import fitted_weights
from linguafluid.spec.proposals import build_candidates, rank
from linguafluid.spec.quantities import Quantity
from linguafluid.spec.weighted import PART_SEPARATOR, shift_of

RNG = np.random.default_rng(3)
A, B, C = RNG.uniform(0, 1, (3, 500))


def test_the_fit_recovers_the_weights_a_proxy_was_made_with() -> None:
    physical = 5.0 + 2.1 * A + 0.9 * B + RNG.normal(0, 0.01, 500)  # any scale and offset: weights sum to 1
    weights, unexplained = fitted_weights(physical, np.column_stack([A, B]))
    np.testing.assert_allclose(weights, [0.7, 0.3], atol=0.005)
    assert unexplained < 1e-3


def test_a_part_the_fit_would_charge_for_is_left_out() -> None:
    physical = 1e6 * (A + B - 0.5 * C)  # C counts against: no nonnegative weight follows it
    weights, unexplained = fitted_weights(physical, np.column_stack([A, B, C]))
    assert weights[2] == 0 and weights[0] == pytest.approx(0.5, abs=0.01)
    assert 0.05 < unexplained < 0.5  # what C explained is left over, and said
    assert fitted_weights(A - B, np.column_stack([A, B])) is None  # one part alone is a plain candidate already
    assert fitted_weights(np.ones(500), np.column_stack([A, B])) is None  # a constant proxy ranks nothing


def test_rank_weights_each_placements_parts_into_one_candidate() -> None:
    observations = np.column_stack([RNG.uniform(-1, 1, 400), RNG.uniform(-1, 1, 400)])
    quantities = [Quantity("energy", "obs[0]", 0.0), Quantity("effort", "obs[1]", 0.0)]
    physical = -(3.0 * np.abs(observations[:, 0]) + np.abs(observations[:, 1]))
    proposals = build_candidates("The flow is calm", quantities, observations, None, physical)
    parts = [c for c in proposals.candidates if " alone, " in c.name]
    assert len(parts) == len(proposals.groups) * 2 == 24  # 6 placements x 2 goals, a part per quantity
    # a part's reward: how near its quantity is to the target (what an embedder's cosine would order alike)
    rewards = [_nearness(c, observations) for c in proposals.candidates]
    before = len(proposals.candidates)
    ranked = rank(proposals, rewards)
    weighted = [c for c in ranked if c.kind == "weighted"]
    equal = [c for c in ranked if c.kind == "equal"]
    assert len(ranked) == before + len(weighted) + len(equal) and len(weighted) == len(equal) == 12
    assert all({p.weight for p in c.spec.parts} == {0.5} for c in equal if isinstance(c.spec, WeightedSpec))
    for candidate in weighted:
        energy, effort = (part.weight for part in sorted(candidate.spec.parts, key=_reads_effort))
        assert energy > effort  # the proxy charges three times as much for energy
        assert candidate.unexplained_by_parts is not None and candidate.unexplained_by_parts < 0.2
        assert all(PART_SEPARATOR in text for text in candidate.descriptions)
        assert shift_of(candidate.spec) == 0.0  # no termination, no shift
    assert ranked[0].tau_a >= max(c.tau_a for c in ranked if " alone, " in c.name)  # the sum beats either part
    assert max(c.tau_a for c in weighted) > max(c.tau_a for c in equal)  # the fit follows the proxy better
    assert all(c.unexplained_by_parts is None for c in ranked if isinstance(c.spec, RewardSpec))


def test_a_termination_shift_moves_every_part() -> None:
    observations = np.column_stack([RNG.uniform(-1, 1, 300), RNG.uniform(-1, 1, 300)])
    quantities = [Quantity("angle", "obs[0]", 0.0), Quantity("cart", "obs[1]", 0.0)]
    physical = -(np.abs(observations[:, 0]) + np.abs(observations[:, 1]))
    proposals = build_candidates("Upright", quantities, observations, None, physical, termination="failure")
    rewards = [_nearness(c, observations) - 0.5 for c in proposals.candidates]  # below 0 somewhere: ending pays
    weighted = [c for c in rank(proposals, rewards) if isinstance(c.spec, WeightedSpec)]
    assert {c.kind for c in weighted} == {"weighted", "equal"}
    for candidate in weighted:
        shifts = {part.spec.transform.shift for part in candidate.spec.parts}
        assert len(shifts) == 1 and shifts.pop() > 0  # the same shift on each part: the sum moves by it
        assert candidate.judgement is not None and "quits" not in candidate.judgement.verdict


def _reads_effort(part: SpecPart) -> bool:
    return "effort" in part.spec.template.format


def _nearness(candidate: Candidate, observations: np.ndarray) -> np.ndarray:
    """A stand-in reward: 1 - |x| averaged over the quantities the candidate's sentence names (obs[0] is the first
    quantity, obs[1] the second)."""
    assert isinstance(candidate.spec, RewardSpec)  # rank makes the weighted ones
    text = candidate.spec.template.format
    columns = [i for i, names in enumerate((("energy", "angle"), ("effort", "cart"))) if any(n in text for n in names)]
    return 1.0 - np.mean(np.abs(observations[:, columns]), axis=1)
