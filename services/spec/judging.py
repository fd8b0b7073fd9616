"""Judging a reward before training on it: the checks the prompt lab (`linguafluid prompts`) and the embedder's
`POST /v1/specs/{id}/check` share, with the lab's vocabulary of verdicts.

- `trapped`: the passive rest state scores too high (above much more of the states than the physics puts it), or
  the goal leads it by too little of the reward's range compared with the physical reward's lead;
- `misaimed`: some state scores more than `GOAL_TOP_MARGIN` of the reward's range above the goal's own sentence,
  so a policy that maximises the reward settles beside the goal, not at it;
- `flat`: the reward hardly varies;
- `weak`: it ranks the states with Kendall tau below `MIN_TAU` against the physical reward;
- `quits`: on an env that ends an episode on failure (CartPole, most MuJoCo tasks), some state scores below 0, so
  ending the episode early pays there;
- `stalls`: on an env that ends an episode on success (Acrobot, MountainCar), some state before success scores
  above 0, so putting success off pays.

How an env terminates (`termination_of`) is read off seeded rollouts of its own reward: episodes that end before
their time limit, in an env whose steps pay on average, end on failure; in one whose steps cost, on success.

A verdict is `ok`, or the failing words joined by '+', each with its reason. docs/results/prompt-search.md shows how
the thresholds separate the rewards that trained from those that did not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

# The reward may rank the rest state above at most this share more of the states than the physics does ...
MAX_REST_EXCESS = 0.25
# ... the goal (or its neighbourhood) must lead the rest state by at least this fraction of the physical lead ...
MIN_MARGIN_RATIO = 0.3
# ... no state may score more than this share of the reward's range above the goal's own sentence ...
GOAL_TOP_MARGIN = 0.02
# ... and the reward must rank the states with at least this Kendall tau, and vary at all.
MIN_TAU = 0.3
MIN_SPREAD = 1e-4


def share_below(values: np.ndarray, value: float) -> float:
    """The share of `values` strictly below `value` (a percentile in [0, 1])."""
    return float(np.mean(values < value))


def lead(values: np.ndarray, top: float, rest: float) -> float:
    """How far `top` leads `rest`, as a share of the range of `values` (0 where they do not vary)."""
    span = float(np.ptp(values))
    return (top - rest) / span if span > 0 else 0.0


def trap_reasons(
    rest_share: float, rest_physical_share: float, margin: float, physical_margin: float, of: str
) -> list[str]:
    """Why the rest state is a trap, if it is: `of` names what the goal's lead is measured from."""
    reasons = []
    if rest_share - rest_physical_share > MAX_REST_EXCESS:
        reasons.append(
            f"the rest state scores above {rest_share:.0%} of the states, the physics puts it above "
            f"{rest_physical_share:.0%} (at most {MAX_REST_EXCESS:.0%} more)"
        )
    ratio = margin / physical_margin if physical_margin > 0 else math.inf
    if ratio < MIN_MARGIN_RATIO:
        reasons.append(
            f"{of} leads the rest state by {margin:.0%} of the reward's range, {ratio:.2f} of the physical "
            f"reward's lead (needs {MIN_MARGIN_RATIO})"
        )
    return reasons


def goal_excess(rewards: np.ndarray, goal_reward: float) -> float:
    """How far the best-scoring state rises above the goal's own reward, as a share of the reward's range."""
    return max(0.0, lead(rewards, float(np.max(rewards)), goal_reward))


def misaimed_reason(excess: float) -> str | None:
    if excess <= GOAL_TOP_MARGIN:
        return None
    return (
        f"a state scores {excess:.0%} of the reward's range above the goal's own sentence "
        f"(at most {GOAL_TOP_MARGIN:.0%}): the reward's top is beside the goal, not at it"
    )


Termination = Literal["failure", "success"]  # how an env ends an episode before its time limit; None: it never does
TERMINATIONS: tuple[Termination, ...] = ("failure", "success")


def termination_of(rewards: np.ndarray, terminated: np.ndarray) -> Termination | None:
    """How an env terminates, from the env's own rewards and `terminated` flags of rollout steps: None where no
    episode terminated; "failure" where the steps before a termination pay on average (an alive bonus: ending is
    losing), "success" where they cost (ending is winning) or, at an average of 0, where the ending step pays more
    than the others."""
    rewards, terminated = np.asarray(rewards, dtype=np.float64), np.asarray(terminated, dtype=bool)
    if not terminated.any():
        return None
    ongoing = rewards[~terminated]
    per_step = float(ongoing.mean()) if ongoing.size else 0.0
    if per_step == 0.0:
        return "success" if float(rewards[terminated].mean()) > 0.0 else "failure"
    return "failure" if per_step > 0.0 else "success"


def before_success(semantic: np.ndarray, terminal: np.ndarray | None) -> np.ndarray:
    """The rewards of the samples that did not end an episode (on an env that ends on success: before success)."""
    return semantic if terminal is None else semantic[~np.asarray(terminal, dtype=bool)]


def termination_failures(semantic: np.ndarray, termination: str | None, terminal: np.ndarray | None) -> dict[str, str]:
    """The `quits` or `stalls` check for an env that terminates as `termination` says; `terminal` marks the samples
    that ended an episode (a success state is allowed to score above 0)."""
    if termination is None:
        return {}
    if termination == "failure":
        below = semantic < 0
        if below.any():
            low = float(semantic.min())
            return {
                "quits": f"{below.mean():.0%} of the states score below 0 (down to {low:.3f}): the env ends an "
                f"episode on failure, so ending early pays there (a shift of +{-low:.3f} or more removes it)"
            }
        return {}
    before = before_success(semantic, terminal)
    above = before > 0
    if above.any():
        high = float(before.max())
        return {
            "stalls": f"{above.mean():.0%} of the states before success score above 0 (up to {high:.3f}): the env "
            f"ends an episode on success, so putting it off pays (a shift of {-high:.3f} or less removes it)"
        }
    return {}


def suggested_shift(semantic: np.ndarray, termination: str | None, terminal: np.ndarray | None = None) -> float:
    """The smallest shift that passes the termination check, with 1% of the reward's range to spare; 0 where
    none is needed."""
    if not termination_failures(semantic, termination, terminal):
        return 0.0
    spare = 0.01 * max(float(np.ptp(semantic)), 1e-3)
    if termination == "failure":
        return -float(semantic.min()) + spare
    return -float(before_success(semantic, terminal).max()) - spare


def verdict_of(failures: dict[str, str]) -> tuple[str, list[str]]:
    """`ok`, or the failing checks joined by '+', with one reason each."""
    if not failures:
        return "ok", []
    return "+".join(failures), list(failures.values())


def failures_of(
    semantic: np.ndarray,
    *,
    trap: list[str],
    excess: float | None,
    spread: float,
    tau: float,
    ranked: str,
    termination: str | None,
    terminal: np.ndarray | None,
) -> dict[str, str]:
    """Every check, from a reward's figures: the trap's reasons (`trap_reasons`), the goal's excess (None where no
    goal state was sampled), the spread, tau over "`ranked` states" (NaN: no ranking), the termination check. The
    one place a verdict's words are chosen, for the lab and the embedder's check route alike."""
    failures: dict[str, str] = {}
    if trap:
        failures["trapped"] = "; ".join(trap)
    if excess is not None and (reason := misaimed_reason(excess)):
        failures["misaimed"] = reason
    if spread < MIN_SPREAD:
        failures["flat"] = f"the reward hardly varies (std {spread:.2e})"
    if not math.isnan(tau) and tau < MIN_TAU:
        failures["weak"] = f"it ranks {ranked} states with tau {tau:.2f} (needs {MIN_TAU})"
    failures.update(termination_failures(semantic, termination, terminal))
    return failures


@dataclass
class SampleJudgement:
    """The checks that apply to a set of sample states with their physical rewards."""

    kendall_tau: float
    spearman_rho: float
    spread: float
    rest_share: float | None = None  # share of the samples scoring below the rest state
    rest_physical_share: float | None = None
    goal_excess: float | None = None
    termination: str | None = None  # how the env ends an episode, where it does: "failure" or "success"
    verdict: str = "ok"
    reasons: list[str] = field(default_factory=list)


def judge_samples(
    semantic: np.ndarray,
    physical: np.ndarray,
    *,
    rest_index: int | None = None,
    goal_index: int | None = None,
    termination: str | None = None,
    terminal: np.ndarray | None = None,
) -> SampleJudgement:
    """Rank agreement and the trap, goal-at-the-top, flatness, weakness and termination checks over sample states
    (`termination`: how the env ends an episode, where it does; `terminal`: which samples ended one)."""
    from linguafluid.spec.correlation import rank_correlations  # scipy: only where states are judged

    tau, rho = rank_correlations(semantic, physical)
    judged = SampleJudgement(kendall_tau=tau, spearman_rho=rho, spread=float(np.std(semantic)), termination=termination)
    trap: list[str] = []
    if rest_index is not None:
        judged.rest_share = share_below(semantic, float(semantic[rest_index]))
        judged.rest_physical_share = share_below(physical, float(physical[rest_index]))
        top, physical_top = (
            (float(semantic[goal_index]), float(physical[goal_index]))
            if goal_index is not None
            else (float(np.max(semantic)), float(np.max(physical)))
        )
        trap = trap_reasons(
            judged.rest_share,
            judged.rest_physical_share,
            lead(semantic, top, float(semantic[rest_index])),
            lead(physical, physical_top, float(physical[rest_index])),
            of="the goal" if goal_index is not None else "the best state",
        )
    if goal_index is not None:
        judged.goal_excess = goal_excess(semantic, float(semantic[goal_index]))
    failures = failures_of(
        semantic,
        trap=trap,
        excess=judged.goal_excess,
        spread=judged.spread,
        tau=tau,
        ranked="the",
        termination=termination,
        terminal=terminal,
    )
    judged.verdict, judged.reasons = verdict_of(failures)
    return judged
