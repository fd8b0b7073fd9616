"""The lab itself: score every candidate on the same states and judge it."""

from __future__ import annotations

import math

import numpy as np
from linguafluid.spec.judging import failures_of, termination_of, trap_reasons, verdict_of
from linguafluid.spec.scorer import SpecScorer
from linguafluid.trainer.config import TaskConfig
from linguafluid.trainer.prompts.analysis import analyse, attractor_check, coordinate_profiles, tau_of
from linguafluid.trainer.prompts.candidates import Candidate, CandidateSpec
from linguafluid.trainer.prompts.sampling import StateSample, policies_in
from linguafluid.trainer.reward import client_from_config

LAB_TIMEOUT_S = 600.0  # the longest a chunk of the lab's sentences may take to embed


def evaluate_candidates(
    config: TaskConfig,
    specs: list[CandidateSpec],
    samples: list[StateSample],
    *,
    embedder_url: str | None,
    flat_fraction: float = 0.01,
    sentence_samples: list[StateSample] | None = None,
) -> list[Candidate]:
    """Every candidate over the same states; in the order given (the config's own first).

    Distinct sentences per 1e5 steps are counted over `sentence_samples` (long rollouts, described but not embedded)
    where given, else over the rollout states among `samples`; fewer than 1e5 steps are scaled up linearly, which
    overstates the count of a template whose sentences repeat."""
    box = config.sim_task.state_box
    physical = np.array([s.physical for s in samples])
    terminal = np.array([s.terminated for s in samples])
    policies = np.array([s.policy for s in samples])
    is_grid = policies == "grid"
    termination = termination_of(physical[~is_grid], terminal[~is_grid])  # rollout steps only: a grid has no time
    rollout_policies = policies_in(samples)
    grid = [s for s in samples if s.policy == "grid"]
    counted = sentence_samples if sentence_samples is not None else [s for s in samples if s.policy != "grid"]
    candidates = []
    for spec in specs:
        # the lab embeds thousands of new sentences in chunks of 1,024: on a loaded CPU one chunk can take minutes
        timeout = max(config.embedder.timeout_s, LAB_TIMEOUT_S)
        client = client_from_config(config.embedder.model_copy(update={"timeout_s": timeout}), url=embedder_url)
        try:
            scorer = SpecScorer(spec.reward_spec(), client)
            semantic, descriptions = scorer.score(
                [s.obs for s in samples], [s.info for s in samples], actions=[s.action for s in samples]
            )
            analysis = analyse(physical, semantic, flat_fraction=flat_fraction)
            analysis.distinct_sentences = len(set(descriptions))
            sentences = (
                set(scorer.describe([s.obs for s in counted], [s.info for s in counted], [s.action for s in counted]))
                if counted
                else set()
            )
            attractor, profiles = None, []
            if box is not None and grid:
                attractor = attractor_check(box, grid, semantic[is_grid])
                profiles = coordinate_profiles(box, scorer, grid[0].action)
            candidate = Candidate(
                spec=spec,
                served_model=scorer.spec.model or spec.model or "default",
                analysis=analysis,
                box_tau=tau_of(physical[is_grid], semantic[is_grid]),
                rollout_tau=tau_of(physical[~is_grid], semantic[~is_grid]),
                policy_tau={p: tau_of(physical[policies == p], semantic[policies == p]) for p in rollout_policies},
                attractor=attractor,
                profiles=profiles,
                sentences_per_1e5_steps=len(sentences) * 1e5 / len(counted) if counted else 0.0,
                physical=physical,
                semantic=semantic,
                termination=termination,
                terminal=terminal,
            )
            candidate.verdict, candidate.reasons = judge(candidate)
            candidates.append(candidate)
        finally:
            client.close()
    return candidates


def judge(candidate: Candidate) -> tuple[str, list[str]]:
    """`ok`, or the failing checks joined by '+', with one reason each: `linguafluid.spec.judging.failures_of` over
    the candidate's figures (tau over the box's states where the task declares a box, else over the rollouts')."""
    a = candidate.attractor
    trap = (
        trap_reasons(
            a.rest_percentile, a.rest_physical_percentile, a.rest_margin, a.physical_margin, "the goal's neighbourhood"
        )
        if a is not None
        else []
    )
    boxed = not math.isnan(candidate.box_tau)
    failures = failures_of(
        candidate.semantic,
        trap=trap,
        excess=a.goal_excess if a is not None else None,
        spread=candidate.analysis.spread,
        tau=candidate.box_tau if boxed else candidate.rollout_tau,
        ranked="the box's" if boxed else "rollout",
        termination=candidate.termination,
        terminal=candidate.terminal,
    )
    return verdict_of(failures)
