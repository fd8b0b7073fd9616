"""Proposals from quantities alone (linguafluid.spec.proposals): what candidates are built, how words are placed,
and how judging and the termination shift rank them. The scoring is the embedder's in tests/embedder and
tests/trainer/test_propose.py; here rewards are given, so the logic around them can be checked exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest
from linguafluid.spec.correlation import kendall_tau_a, rank_correlations
from linguafluid.spec.proposals import GRANULARITIES, PLACEMENTS, build_candidates, rank
from linguafluid.spec.quantities import (
    ProposalError,
    Quantity,
    observation_quantities,
    parse_quantity,
    unexplained_by_fit,
    unexplained_by_groups,
)

RNG = np.random.default_rng(0)
OBS = np.column_stack([RNG.uniform(-1, 1, 400), RNG.uniform(0, 5, 400)])
HEIGHT = Quantity("height", "obs[0]", target=1.0)
PHYSICAL = -np.abs(OBS[:, 0] - 1.0)  # the closer the height to 1, the better


def test_quantities_parse_with_and_without_targets() -> None:
    assert parse_quantity("tip_height=-obs[0] - obs[1]@1.9") == Quantity("tip_height", "-obs[0] - obs[1]", 1.9)
    assert parse_quantity("speed=abs(obs[2])") == Quantity("speed", "abs(obs[2])", None)
    for bad in ("no equals sign", "two words=obs[0]", "x=obs[0]@high"):
        with pytest.raises(ProposalError):
            parse_quantity(bad)
    assert [q.words for q in observation_quantities(9)] == [f"observation {i}" for i in range(6)]


def test_every_granularity_placement_goal_and_transform_is_a_candidate() -> None:
    proposals = build_candidates("The cart is high", [HEIGHT], OBS, None, PHYSICAL)
    names = [c.name for c in proposals.candidates]
    ladders = len(GRANULARITIES) * len(PLACEMENTS) * 2 * 3  # x (user's goal, own goal) x (raw, contrast, projection)
    assert len(names) == len(set(names)) == ladders + 3  # and the plain numbers with three transforms
    for candidate in proposals.candidates:
        template = candidate.spec.template.build()
        assert candidate.descriptions == template.describe_many(OBS, None)
        assert 0.0 <= candidate.unexplained_by_words <= 1.0
    by_range = next(c for c in proposals.candidates if c.name == "5 words by range, own goal, raw")
    assert by_range.spec.goal == "The height is at its target"
    at_target = [d for o, d in zip(OBS[:, 0], by_range.descriptions, strict=True) if abs(o - 1.0) < 0.01]
    assert at_target and set(at_target) == {"The height is at its target"}
    # by quantiles, each of the five words holds about a fifth of the samples
    by_quantiles = next(c for c in proposals.candidates if c.name == "5 words by quantiles, goal, raw")
    _, counts = np.unique(by_quantiles.descriptions, return_counts=True)
    assert len(counts) == 5 and counts.min() > 0.15 * len(OBS)


def test_a_level_without_target_puts_its_best_word_where_the_proxy_is_higher() -> None:
    speed = Quantity("speed", "obs[1]")
    rewarded = build_candidates("Fast", [speed], OBS, None, OBS[:, 1])
    punished = build_candidates("Slow", [speed], OBS, None, -OBS[:, 1])
    assert next(c for c in rewarded.candidates if "own goal" in c.name).spec.goal.endswith("is high")
    assert next(c for c in punished.candidates if "own goal" in c.name).spec.goal.endswith("is low")


def test_ranking_prefers_ok_then_tau_a_and_shifts_for_termination() -> None:
    proposals = build_candidates("The cart is high", [HEIGHT], OBS, None, PHYSICAL, termination="failure")
    # a reward per sample for each candidate: its words ranked as the physics ranks them, below 0 for the worst
    rewards = []
    for candidate in proposals.candidates:
        means = {
            d: PHYSICAL[[i for i, e in enumerate(candidate.descriptions) if e == d]].mean() for d in candidate.sentences
        }
        rewards.append(np.array([means[d] for d in candidate.descriptions]) + 0.5)
    ranked = rank(proposals, rewards)
    assert [c.rank for c in ranked] == list(range(1, len(ranked) + 1))
    assert all(c.judgement is not None and c.judgement.verdict == "ok" for c in ranked)  # shifted: none quits
    assert all(c.spec.transform.shift > 0 for c in ranked)  # each needed one, as its rewards went below 0
    taus = [c.tau_a for c in ranked]
    assert taus == sorted(taus, reverse=True)
    assert ranked[0].name.startswith("numbers")  # the plain number ties least


def test_tau_a_counts_ties_against_a_ranking_tau_b_forgives() -> None:
    physical = np.linspace(0, 1, 100)
    coarse = np.floor(physical * 2.999)  # three levels, in the right order
    tau_b, _ = rank_correlations(coarse, physical)
    assert tau_b > 0.8 > kendall_tau_a(coarse, physical) > 0.6
    assert kendall_tau_a(physical, physical) == pytest.approx(1.0)
    assert math.isnan(kendall_tau_a(np.ones(10), physical[:10]))


def test_what_words_and_quantities_leave_unexplained() -> None:
    physical = np.array([1.0, 2.0, 3.0, 4.0])
    assert unexplained_by_groups(physical, ["a", "a", "b", "b"]) == pytest.approx(0.2)  # (4 x 0.25) / 5
    assert unexplained_by_groups(physical, ["a", "b", "c", "d"]) == 0.0
    values = OBS[:, :1]
    assert unexplained_by_fit(values[:, 0] ** 2 - values[:, 0], values) == pytest.approx(0.0, abs=1e-12)
    effort = RNG.normal(size=len(OBS))  # what the quantities do not see
    assert unexplained_by_fit(values[:, 0] + effort, values) > 0.5


@pytest.mark.parametrize(
    ("quantities", "message"),
    [
        ([], "no quantities"),
        ([Quantity(f"q{i}", f"obs[{i % 2}]") for i in range(5)], "at most 4"),
        ([Quantity("flat", "obs[0] * 0")], "take one value"),
        ([Quantity("bad", "obs[7]")], "IndexError"),
    ],
)
def test_bad_quantities_are_named(quantities: list[Quantity], message: str) -> None:
    with pytest.raises(ProposalError, match=message):
        build_candidates("goal", quantities, OBS, None, PHYSICAL)


def test_the_fit_is_the_same_at_any_scale_and_holds_a_pde_that_blew_up() -> None:
    """1 - R^2 does not depend on the proxy's or the quantities' units; an energy near 1e200 (controlgym's Fisher
    under random play) squared would overflow, and the fit must not fail on it (the service once answered 500)."""
    import numpy as np
    from linguafluid.spec.quantities import unexplained_by_fit

    rng = np.random.default_rng(0)
    values = rng.normal(size=(200, 2))
    proxy = -(values[:, 0] ** 2) + 0.1 * rng.normal(size=200)
    plain = unexplained_by_fit(proxy, values)
    assert 0.0 < plain < 0.05  # the square of the first quantity explains nearly all of it
    assert abs(unexplained_by_fit(proxy * 1e150, values * 1e180) - plain) < 1e-12
