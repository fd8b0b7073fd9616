"""What a candidate's rewards say about it: rank agreement, flat ranges, the attractor check, profiles."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from linguafluid.sim.state_boxes import StateBox
from linguafluid.spec.correlation import rank_correlations
from linguafluid.spec.judging import goal_excess
from linguafluid.spec.scorer import SpecScorer
from linguafluid.trainer.prompts.sampling import StateSample
from scipy.stats import kendalltau, spearmanr

# The verdict's thresholds are linguafluid.spec.judging's (shared with the embedder's /v1/specs/{id}/check). The
# shares of far states scoring high are reported but judge nothing: the default pendulum reward has 76% of its
# near-top states far from the goal (upright but fast: states no policy can stay in) and trains as well as physical PPO.
FAR = 1.0  # distance from the goal (StateBox.distance) beyond which a state is far
HIGH = 0.1  # a state scoring within this share of the reward's range below the goal's own reward scores like it
NEAR = 0.4  # and within which it is the goal's neighbourhood


@dataclass
class Analysis:
    kendall_tau: float
    spearman_rho: float
    monotonicity_violations: float  # share of adjacent physical-reward bins where the semantic mean goes down
    flat_ranges: list[tuple[float, float]]  # physical-reward ranges over which the semantic reward is flat
    spread: float  # standard deviation of the semantic reward
    distinct_sentences: int = 0
    bins: list[dict[str, float]] = field(default_factory=list)


def analyse(physical: np.ndarray, semantic: np.ndarray, *, bins: int = 20, flat_fraction: float = 0.01) -> Analysis:
    """Rank agreement and shape of semantic vs physical reward over equal-count bins of the physical reward.

    Adjacent bins whose mean semantic rewards differ by less than `flat_fraction` of the semantic range are flat;
    runs of at least two such bins are reported as flat ranges of the physical reward.
    """
    order = np.argsort(physical, kind="stable")
    groups = [g for g in np.array_split(order, min(bins, len(order))) if len(g)]
    centres = [(float(physical[g].min()), float(physical[g].max()), float(semantic[g].mean())) for g in groups]
    semantic_range = float(np.ptp(semantic))
    threshold = flat_fraction * semantic_range
    steps = np.diff([c[2] for c in centres])
    violations = float(np.mean(steps < -threshold)) if len(steps) else 0.0
    flat: list[tuple[float, float]] = []
    run_start = None
    for i, step in enumerate([*steps, math.inf]):
        if abs(step) <= threshold and run_start is None:
            run_start = i
        elif abs(step) > threshold and run_start is not None:
            flat.append((centres[run_start][0], centres[i][1]))
            run_start = None
    if semantic_range == 0:
        tau = rho = math.nan
        flat = [(float(physical.min()), float(physical.max()))]
    else:
        tau = float(kendalltau(semantic, physical).statistic)
        rho = float(spearmanr(semantic, physical).statistic)
    return Analysis(
        kendall_tau=tau,
        spearman_rho=rho,
        monotonicity_violations=violations,
        flat_ranges=flat,
        spread=float(np.std(semantic)),
        bins=[{"physical_low": lo, "physical_high": hi, "semantic_mean": m} for lo, hi, m in centres],
    )


@dataclass
class AttractorCheck:
    """Where the reward puts the passive rest state, next to where the physical reward puts it (over the box)."""

    rest_reward: float  # the zero-action fixed point
    goal_reward: float  # the goal state itself
    neighbourhood_reward: float  # mean over box states within NEAR of the goal
    rest_percentile: float  # share of the box's states that score below the rest state
    rest_physical_percentile: float  # the same share by the physical reward
    rest_margin: float  # (neighbourhood - rest) / the reward's range over the box
    physical_margin: float  # the same by the physical reward
    far_high_share: float  # of the box states scoring within HIGH of the goal's own reward, the share beyond FAR
    above_rest_far_share: float  # of the box states scoring above the rest state, the share farther than FAR
    goal_excess: float = 0.0  # how far the box's best state scores above the goal, as a share of the range

    @property
    def rest_excess(self) -> float:
        """How much higher the reward ranks the rest state than the physics does (share of the box)."""
        return self.rest_percentile - self.rest_physical_percentile

    @property
    def margin_ratio(self) -> float:
        """The goal's lead over the rest state, as a fraction of the lead the physical reward gives it."""
        return self.rest_margin / self.physical_margin if self.physical_margin > 0 else math.inf


def attractor_check(box: StateBox, grid: list[StateSample], grid_rewards: np.ndarray) -> AttractorCheck:
    distances = np.array([box.distance(s.point or {}, box.goal) for s in grid])
    physical = np.array([s.physical for s in grid])
    near = distances <= NEAR

    def standing(values: np.ndarray, rest: float, goal: float) -> tuple[float, float, float]:
        """(neighbourhood mean, rest percentile, rest margin) of one reward over the box."""
        neighbourhood = float(values[near].mean()) if near.any() else goal
        span = float(np.ptp(values)) or math.inf
        return neighbourhood, float(np.mean(values < rest)), (neighbourhood - rest) / span

    def far_share(selected: np.ndarray) -> float:
        return float(np.mean(distances[selected] > FAR)) if selected.any() else 0.0

    rest, goal = (float(v) for v in grid_rewards[-2:])  # the rest and goal states close the grid (box_samples)
    neighbourhood, percentile, margin = standing(grid_rewards, rest, goal)
    _, physical_percentile, physical_margin = standing(physical, physical[-2], physical[-1])
    return AttractorCheck(
        rest_reward=rest,
        goal_reward=goal,
        neighbourhood_reward=neighbourhood,
        rest_percentile=percentile,
        rest_physical_percentile=physical_percentile,
        rest_margin=margin,
        physical_margin=physical_margin,
        far_high_share=far_share(grid_rewards >= goal - HIGH * (float(np.ptp(grid_rewards)) or math.inf)),
        above_rest_far_share=far_share(grid_rewards > rest),
        goal_excess=goal_excess(grid_rewards, goal),
    )


@dataclass
class Profile:
    coordinate: str
    values: list[float]
    rewards: list[float]


def tau_of(physical: np.ndarray, semantic: np.ndarray) -> float:
    """Kendall tau as the evaluation computes it; NaN with fewer than two states (no ranking)."""
    return rank_correlations(semantic, physical)[0] if len(physical) >= 2 else math.nan


def coordinate_profiles(box: StateBox, scorer: SpecScorer, action: Any = None, points: int = 61) -> list[Profile]:
    """The reward along each coordinate of the box through its goal, the others held at the goal's values
    (`action`: what each state is taken to be reached by, where the template reads it)."""
    profiles = []
    for name, (low, high) in box.ranges.items():
        values = np.linspace(low, high, points)
        states = [box.point({**box.goal, name: float(v)}) for v in values]
        actions = [action] * len(states) if action is not None else None
        rewards, _ = scorer.score([obs for obs, _, _ in states], [info for _, info, _ in states], actions=actions)
        profiles.append(Profile(name, values.tolist(), rewards.tolist()))
    return profiles
