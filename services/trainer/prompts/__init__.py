"""`prompts`: judge a semantic reward (model, goal, template, transform) before spending a training run on it.

States come from the task's whole state box (a grid over its physical coordinates) and from rollouts of random,
zero-action and, with `--policy RUN`, trained policies; each state keeps its physical reward. Per candidate:

- rank agreement with the physical reward (Kendall tau, Spearman rho) over the box and over the rollouts, flat
  ranges and monotonicity violations; tau also per rollout policy, since with `--policy` of a physical-reward run
  the trained states are where a good policy spends its time, and a reward that cannot rank them gives PPO
  nothing to refine;
- the attractor check: the reward of the passive rest state (pendulum hanging still, Burgers under zero control,
  cylinder at xi = 0) against the goal's neighbourhood, and the share of states that score above the rest state
  while far from the goal. A reward that ranks rollouts well can still make the rest state a trap;
- one-dimensional profiles (reward against each coordinate, the others at their goal values), plotted;
- distinct sentences per 1e5 rollout steps (cache pressure and embedding cost);
- a verdict: `ok`, or the words naming what fails (`trapped`, `flat`, `weak`), with the reasons; the shares of far
  states that score high are reported beside it.

The package, one job a module:

    sampling     the states: the state box's grid, rollouts of random, zero and trained policies
    candidates   what is judged: a file of candidates, or the config's reward crossed with templates and goals;
                 a judged candidate's figures
    analysis     what the rewards say: rank agreement, flat ranges, the attractor check, profiles
    lab          scoring every candidate on the same states (`linguafluid.spec.scorer`) and judging it
                 (`linguafluid.spec.judging`, the checks the embedder's check route makes too)
    report       report.md, report.json and the figures
    propose      `prompts propose`: rollouts, the proxy, the service's ranked candidates (POST /v1/proposals), files
    trials       `--refine`'s trials on Optuna: a study per round, successive halving, fitness on held seeds
    halving      `--halving sync`: a rung's better half goes on once the whole rung is scored
    trial_results  the trials of a round read back from the storage, one result per candidate
    refine       `--refine`'s rounds: propose, train the leaders, propose again on their states; the winner, report
    commands     the two commands, from their parsed command lines
"""

from linguafluid.trainer.prompts.analysis import Analysis, AttractorCheck, Profile, analyse, attractor_check
from linguafluid.trainer.prompts.candidates import (
    Candidate,
    CandidateSpec,
    cross_candidates,
    load_candidates,
    load_goals,
    load_templates,
)
from linguafluid.trainer.prompts.lab import LAB_TIMEOUT_S, evaluate_candidates, judge
from linguafluid.trainer.prompts.report import report_markdown, write_report
from linguafluid.trainer.prompts.sampling import (
    ROLLOUT_POLICIES,
    StateSample,
    box_samples,
    collect_states,
    zero_action,
)

__all__ = [
    "LAB_TIMEOUT_S",
    "ROLLOUT_POLICIES",
    "Analysis",
    "AttractorCheck",
    "Candidate",
    "CandidateSpec",
    "Profile",
    "StateSample",
    "analyse",
    "attractor_check",
    "box_samples",
    "collect_states",
    "cross_candidates",
    "evaluate_candidates",
    "judge",
    "load_candidates",
    "load_goals",
    "load_templates",
    "report_markdown",
    "write_report",
    "zero_action",
]
