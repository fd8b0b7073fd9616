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


def test_termination_is_read_off_the_rewards_before_it() -> None:
    from linguafluid.spec.judging import termination_of

    alive = np.ones(20)  # CartPole: +1 a step, the episode ends when the pole falls
    ended = np.zeros(20, dtype=bool)
    assert termination_of(alive, ended) is None  # never seen: no rule
    ended[[9, 19]] = True
    assert termination_of(alive, ended) == "failure"
    assert termination_of(-alive, ended) == "success"  # Acrobot: -1 a step, it ends at the bar
    bonus = np.zeros(20)
    bonus[[9, 19]] = 100.0  # MountainCarContinuous without effort: 0 a step, +100 at the flag
    assert termination_of(bonus, ended) == "success"


def test_a_negative_reward_on_an_env_that_ends_on_failure_quits_and_the_shift_mends_it() -> None:
    from linguafluid.spec.judging import suggested_shift

    semantic = 0.1 * PHYSICAL + 0.5  # ordered like the physics, but below 0 for the worse half
    judged = judge_samples(semantic, PHYSICAL, termination="failure")
    assert judged.verdict == "quits" and "ending early pays" in judged.reasons[0]
    shift = suggested_shift(semantic, "failure")
    assert shift > 0 and judge_samples(semantic + shift, PHYSICAL, termination="failure").verdict == "ok"
    assert judge_samples(semantic, PHYSICAL, termination=None).verdict == "ok"  # no termination: no sign rule


def test_a_positive_reward_before_success_stalls_but_success_itself_may_pay() -> None:
    from linguafluid.spec.judging import suggested_shift

    semantic = 0.1 * PHYSICAL + 0.5
    terminal = np.zeros(50, dtype=bool)
    judged = judge_samples(semantic, PHYSICAL, termination="success", terminal=terminal)
    assert judged.verdict == "stalls" and "putting it off pays" in judged.reasons[0]
    shift = suggested_shift(semantic, "success", terminal)
    assert shift < 0 and judge_samples(semantic + shift, PHYSICAL, termination="success").verdict == "ok"
    terminal[:5] = True  # the five best samples are the success states: only they score above 0 now
    cut = 0.5 * (semantic[4] + semantic[5])
    assert judge_samples(semantic - cut, PHYSICAL, termination="success", terminal=terminal).verdict == "ok"
