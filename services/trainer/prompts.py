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
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from linguafluid.client import RewardClient
from linguafluid.sim.state_boxes import StateBox
from linguafluid.sim.tasks import get_task
from linguafluid.spec import TemplateSpec, TransformSpec
from linguafluid.spec.correlation import rank_correlations
from linguafluid.spec.judging import MIN_SPREAD, MIN_TAU, goal_excess, misaimed_reason, trap_reasons, verdict_of
from linguafluid.spec.templates import StateTemplate
from linguafluid.trainer.config import ConfigError, TaskConfig
from linguafluid.trainer.envs import make_env
from linguafluid.trainer.evaluate import episode_steps, load_policy
from linguafluid.trainer.records import write_json
from linguafluid.trainer.reward import client_from_config
from pydantic import BaseModel, ConfigDict, ValidationError
from scipy.stats import kendalltau, spearmanr
from tqdm import tqdm

ROLLOUT_POLICIES = ("random", "zero")
# The verdict's thresholds are linguafluid.spec.judging's (shared with the embedder's /v1/specs/{id}/check). The
# shares of far states scoring high are reported but judge nothing: the default pendulum reward has 76% of its
# near-top states far from the goal (upright but fast: states no policy can stay in) and trains as well as physical PPO.
FAR = 1.0  # distance from the goal (StateBox.distance) beyond which a state is far
HIGH = 0.1  # a state scoring within this share of the reward's range below the goal's own reward scores like it
NEAR = 0.4  # and within which it is the goal's neighbourhood


@dataclass
class StateSample:
    obs: np.ndarray
    info: dict[str, Any]
    physical: float
    policy: str  # "grid", "random", "zero", "trained"
    point: dict[str, float] | None = None  # the state box coordinates, for grid states


class CandidateSpec(BaseModel):
    """One semantic reward to judge: the four things a config's reward is made of."""

    model_config = ConfigDict(extra="forbid")

    name: str
    model: str | None = None  # None: the embedder's default
    goal: str
    template: TemplateSpec
    reward_transform: TransformSpec = TransformSpec()

    @classmethod
    def of_config(cls, config: TaskConfig, name: str = "config", model: str | None = None) -> CandidateSpec:
        return cls(
            name=name,
            model=model or config.embedder.model,
            goal=config.goal,
            template=config.template,
            reward_transform=config.reward_transform,
        )


def load_candidates(path: Path) -> list[CandidateSpec]:
    """A YAML list of candidates: {name, goal, template: {format, quantities, labels}, reward_transform?, model?}."""
    raw = yaml.safe_load(path.read_text())
    if not isinstance(raw, list) or not raw:
        raise ConfigError(f"{path}: expected a list of candidates (name, goal, template, reward_transform, model)")
    try:
        specs = [CandidateSpec.model_validate(item) for item in raw]
        for spec in specs:
            spec.template.build()
    except (ValidationError, ValueError) as error:
        raise ConfigError(f"{path}: {error}") from None
    return specs


def load_templates(config: TaskConfig, path: Path | None) -> dict[str, TemplateSpec]:
    if path is None:
        return {"config": config.template}
    raw = yaml.safe_load(path.read_text())
    if not isinstance(raw, dict) or not raw:
        raise ConfigError(f"{path}: expected a mapping of template name -> template (format, quantities, labels)")
    templates = {name: TemplateSpec.model_validate(spec) for name, spec in raw.items()}
    for template in templates.values():
        template.build()
    return templates


def load_goals(config: TaskConfig, path: Path | None) -> list[str]:
    if path is None:
        return [config.goal]
    goals = [line.strip() for line in path.read_text().splitlines() if line.strip() and not line.startswith("#")]
    if not goals:
        raise ConfigError(f"{path} holds no goal sentences (one per line)")
    return goals


def cross_candidates(
    config: TaskConfig, models: list[str | None], goals: list[str], templates: dict[str, TemplateSpec]
) -> list[CandidateSpec]:
    """The config's own reward first, then every other (model, goal, template) with the config's transform."""
    own = CandidateSpec.of_config(config)
    specs = [own]
    for model, goal, (name, template) in itertools.product(models, goals, templates.items()):
        spec = CandidateSpec(
            name=name, model=model, goal=goal, template=template, reward_transform=config.reward_transform
        )
        if (spec.model or own.model, spec.goal, spec.template) != (own.model, own.goal, own.template):
            specs.append(spec)
    return specs


def box_samples(box: StateBox, per_axis: int) -> list[StateSample]:
    """A regular grid of `per_axis` points per coordinate over the box (41 x 41 for the pendulum by default),
    then the rest state and the goal, in that order (the attractor check reads them there)."""
    axes = {name: np.linspace(low, high, per_axis) for name, (low, high) in box.ranges.items()}
    points = [
        {name: float(v) for name, v in zip(axes, values, strict=True)} for values in itertools.product(*axes.values())
    ]
    samples = []
    for point in [*points, dict(box.rest), dict(box.goal)]:
        obs, info, physical = box.point(point)
        samples.append(StateSample(obs, info, physical, "grid", point))
    return samples


def collect_states(
    config: TaskConfig,
    count: int,
    *,
    policies: tuple[str, ...] = ROLLOUT_POLICIES,
    run: Path | None = None,
    seed: int = 0,
) -> list[StateSample]:
    """About `count` states, shared among the policies, from seeded episodes."""
    env = make_env(config)
    env.action_space.seed(seed)
    actors: dict[str, Any] = {
        "random": lambda obs: env.action_space.sample(),
        "zero": lambda obs: np.zeros(env.action_space.shape, dtype=env.action_space.dtype),
    }
    chosen = list(policies)
    if run is not None:
        model = load_policy(run / "model.zip")
        actors["trained"] = lambda obs: model.predict(obs, deterministic=True)[0]
        chosen.append("trained")
    samples: list[StateSample] = []
    per_policy = math.ceil(count / len(chosen))
    episode = 0
    bar = tqdm(total=per_policy * len(chosen), desc=f"collecting {config.task} states", unit="state", disable=None)
    try:
        for policy in chosen:
            collected = 0
            while collected < per_policy:
                for step in episode_steps(env, actors[policy], seed + episode):
                    samples.append(StateSample(step.obs, step.info, step.reward, policy))
                    collected += 1
                    bar.update()
                    if collected >= per_policy:
                        break
                episode += 1
    finally:
        bar.close()
        env.close()
    return samples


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


@dataclass
class Candidate:
    spec: CandidateSpec
    served_model: str
    analysis: Analysis  # over every sampled state
    box_tau: float
    rollout_tau: float
    attractor: AttractorCheck | None
    profiles: list[Profile]
    sentences_per_1e5_steps: float  # distinct sentences in the rollouts, scaled to 1e5 steps
    verdict: str = "ok"
    reasons: list[str] = field(default_factory=list)
    # tau over each rollout policy's states alone ("random", "zero", "trained")
    policy_tau: dict[str, float] = field(default_factory=dict)
    physical: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    semantic: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))

    def summary(self) -> dict[str, Any]:
        return {
            "name": self.spec.name,
            "model": self.served_model,
            "goal": self.spec.goal,
            "template": self.spec.template.model_dump(),
            "reward_transform": self.spec.reward_transform.model_dump(exclude_none=True),
            "verdict": self.verdict,
            "reasons": self.reasons,
            "box_kendall_tau": self.box_tau,
            "rollout_kendall_tau": self.rollout_tau,
            "kendall_tau_by_policy": self.policy_tau,
            "attractor": asdict(self.attractor) if self.attractor else None,
            "sentences_per_1e5_steps": self.sentences_per_1e5_steps,
            "analysis": asdict(self.analysis),
            "profiles": [asdict(p) for p in self.profiles],
        }


def judge(candidate: Candidate) -> tuple[str, list[str]]:
    """`ok`, or the failing checks joined by '+', with one reason per failed check (linguafluid.spec.judging)."""
    failures: dict[str, str] = {}
    a = candidate.attractor
    if a is not None:
        trap = trap_reasons(
            a.rest_percentile, a.rest_physical_percentile, a.rest_margin, a.physical_margin, "the goal's neighbourhood"
        )
        if trap:
            failures["trapped"] = "; ".join(trap)
        if reason := misaimed_reason(a.goal_excess):
            failures["misaimed"] = reason
    if candidate.analysis.spread < MIN_SPREAD:
        failures["flat"] = f"the reward hardly varies (std {candidate.analysis.spread:.2e})"
    if not math.isnan(candidate.box_tau) and candidate.box_tau < MIN_TAU:
        failures["weak"] = f"it ranks the box's states with tau {candidate.box_tau:.2f} (needs {MIN_TAU})"
    return verdict_of(failures)


def _rollout_policies(samples: list[StateSample]) -> list[str]:
    """The rollout policies among the samples, in the order they were collected."""
    return [p for p in dict.fromkeys(s.policy for s in samples) if p != "grid"]


def _tau(physical: np.ndarray, semantic: np.ndarray) -> float:
    """Kendall tau as the evaluation computes it; NaN with fewer than two states (no ranking)."""
    return rank_correlations(semantic, physical)[0] if len(physical) >= 2 else math.nan


def _profiles(
    box: StateBox,
    goal: str,
    template: StateTemplate,
    transform: TransformSpec,
    client: RewardClient,
    points: int = 61,
) -> list[Profile]:
    profiles = []
    for name, (low, high) in box.ranges.items():
        values = np.linspace(low, high, points)
        states = [box.point({**box.goal, name: float(v)}) for v in values]
        descriptions = [template.describe(obs, info) for obs, info, _ in states]
        rewards = client.rewards(goal, descriptions, transform=transform)
        profiles.append(Profile(name, values.tolist(), rewards.tolist()))
    return profiles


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
    box = get_task(config.task).state_box
    physical = np.array([s.physical for s in samples])
    policies = np.array([s.policy for s in samples])
    is_grid = policies == "grid"
    rollout_policies = _rollout_policies(samples)
    grid = [s for s in samples if s.policy == "grid"]
    counted = sentence_samples if sentence_samples is not None else [s for s in samples if s.policy != "grid"]
    candidates = []
    for spec in specs:
        # the lab embeds thousands of new sentences in chunks of 1,024: on a loaded CPU one chunk can take minutes
        timeout = max(config.embedder.timeout_s, LAB_TIMEOUT_S)
        client = client_from_config(
            config.embedder.model_copy(update={"model": spec.model, "timeout_s": timeout}), url=embedder_url
        )
        try:
            template, transform = spec.template.build(), spec.reward_transform
            descriptions = [template.describe(s.obs, s.info) for s in samples]
            distinct = sorted(set(descriptions))
            index = {text: i for i, text in enumerate(distinct)}
            scores = client.rewards(spec.goal, distinct, transform=transform)
            semantic = scores[[index[d] for d in descriptions]]
            analysis = analyse(physical, semantic, flat_fraction=flat_fraction)
            analysis.distinct_sentences = len(set(descriptions))
            sentences = {template.describe(s.obs, s.info) for s in counted}
            attractor, profiles = None, []
            if box is not None and grid:
                attractor = attractor_check(box, grid, semantic[is_grid])
                profiles = _profiles(box, spec.goal, template, transform, client)
            candidate = Candidate(
                spec=spec,
                served_model=client.served_model or spec.model or "default",
                analysis=analysis,
                box_tau=_tau(physical[is_grid], semantic[is_grid]),
                rollout_tau=_tau(physical[~is_grid], semantic[~is_grid]),
                policy_tau={p: _tau(physical[policies == p], semantic[policies == p]) for p in rollout_policies},
                attractor=attractor,
                profiles=profiles,
                sentences_per_1e5_steps=len(sentences) * 1e5 / len(counted) if counted else 0.0,
                physical=physical,
                semantic=semantic,
            )
            candidate.verdict, candidate.reasons = judge(candidate)
            candidates.append(candidate)
        finally:
            client.close()
    return candidates


def _fmt(value: float | None, digits: int = 3) -> str:
    return "n/a" if value is None or math.isnan(value) else f"{value:.{digits}f}"


def report_markdown(config: TaskConfig, candidates: list[Candidate], samples: list[StateSample]) -> str:
    sources = ", ".join(f"{sum(s.policy == p for s in samples)} {p}" for p in dict.fromkeys(s.policy for s in samples))
    lines = [
        f"# Prompt lab: {config.task}",
        "",
        f"{len(samples)} states ({sources}); physical metric: the env's reward.",
        "",
        "| candidate | model | transform | verdict | tau box | tau rollouts | rest | near goal | "
        "rest above (physics) | margin (of physics') | far & high | sentences / 1e5 steps |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in candidates:
        a = c.attractor
        lines.append(
            f"| {c.spec.name} | {c.served_model} | {c.spec.reward_transform.kind} | **{c.verdict}** | "
            f"{_fmt(c.box_tau, 2)} | {_fmt(c.rollout_tau, 2)} | {_fmt(a.rest_reward if a else None)} | "
            f"{_fmt(a.neighbourhood_reward if a else None)} | "
            f"{f'{a.rest_percentile:.0%} ({a.rest_physical_percentile:.0%})' if a else 'n/a'} | "
            f"{f'{a.rest_margin:.0%} ({a.margin_ratio:.2f})' if a else 'n/a'} | "
            f"{f'{a.far_high_share:.0%}' if a else 'n/a'} | {c.sentences_per_1e5_steps:,.0f} |"
        )
    rollout_policies = _rollout_policies(samples)
    if rollout_policies:
        lines += ["", "## Tau by rollout policy", "", "| candidate | " + " | ".join(rollout_policies) + " |"]
        lines.append("|---|" + "---|" * len(rollout_policies))
        for c in candidates:
            taus = " | ".join(_fmt(c.policy_tau.get(p, math.nan), 2) for p in rollout_policies)
            lines.append(f"| {c.spec.name} | {taus} |")
    lines += ["", "## Verdicts", ""]
    for c in candidates:
        lines.append(f"- **{c.spec.name}**: {c.verdict}" + (": " + "; ".join(c.reasons) if c.reasons else ""))
    usable = [c for c in candidates if c.verdict == "ok"]
    lines += ["", "## Recommendation", ""]
    if usable:
        best = max(usable, key=lambda c: c.box_tau if not math.isnan(c.box_tau) else -1.0)
        lines.append(f"`{best.spec.name}` passes every check with the best tau over the box ({_fmt(best.box_tau, 2)}).")
    else:
        lines.append("No candidate passes: rewrite the template or contrast it with the rest state before training.")
    return "\n".join(lines) + "\n"


def write_report(
    out: Path, config: TaskConfig, candidates: list[Candidate], samples: list[StateSample], *, plots: bool = True
) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    (out / "report.md").write_text(report_markdown(config, candidates, samples))
    record = {
        "task": config.task,
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "states": len(samples),
        "candidates": [c.summary() for c in candidates],
    }
    write_json(out / "report.json", record)
    if plots:
        from linguafluid.trainer.plots import plot_prompt_candidates, plot_prompt_profiles

        plot_prompt_candidates(candidates, out / "relationships.png")
        if any(c.profiles for c in candidates):
            plot_prompt_profiles(candidates, out / "profiles.png")
    return out
