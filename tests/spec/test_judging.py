"""The judging checks on synthetic samples: each failure is named, and a reward that agrees with the physics is ok."""

from __future__ import annotations

import numpy as np
from linguafluid.spec.judging import GOAL_TOP_MARGIN, judge_samples

PHYSICAL = -np.linspace(0.0, 10.0, 50)  # sample 0 is the goal, sample 49 the rest state (the worst)


def test_a_reward_ordered_like_the_physics_is_ok() -> None:
    judged = judge_samples(0.1 * PHYSICAL + 1.0, PHYSICAL, rest_index=49, goal_index=0)
    assert judged.verdict == "ok" and judged.kendall_tau > 0.999 and judged.goal_excess == 0.0


def test_a_state_beside_the_goal_scoring_above_it_is_misaimed() -> None:
    semantic = 0.1 * PHYSICAL + 1.0
    semantic[3] = semantic[0] + 3 * GOAL_TOP_MARGIN * np.ptp(semantic)
    judged = judge_samples(semantic, PHYSICAL, rest_index=49, goal_index=0)
    assert judged.verdict == "misaimed" and judged.goal_excess > GOAL_TOP_MARGIN
    semantic[3] = semantic[0] + 0.5 * GOAL_TOP_MARGIN * np.ptp(semantic)  # within the margin: on top
    assert judge_samples(semantic, PHYSICAL, rest_index=49, goal_index=0).verdict == "ok"


def test_a_rest_state_scoring_near_the_top_is_trapped() -> None:
    semantic = 0.1 * PHYSICAL + 1.0
    semantic[49] = semantic[1]
    judged = judge_samples(semantic, PHYSICAL, rest_index=49, goal_index=0)
    assert judged.verdict.startswith("trapped") and judged.rest_share > 0.9 and judged.rest_physical_share == 0.0


def test_flat_and_weak_rewards_are_named() -> None:
    assert judge_samples(np.full(50, 0.5), PHYSICAL).verdict == "flat"
    noise = np.random.default_rng(0).normal(size=50)
    judged = judge_samples(noise, PHYSICAL)
    assert "weak" in judged.verdict and abs(judged.kendall_tau) < 0.3
