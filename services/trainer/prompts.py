"""`prompts`: judge goals, templates, models and reward transforms before spending a training run on them.

States come from rollouts of random and zero-action policies (and a trained one with `--policy RUN`); each state
keeps its physical reward. For every (model, goal, template, transform): Kendall tau and Spearman rho against the
physical reward, the share of monotonicity violations, the flat ranges of the physical reward (where the semantic
reward changes less than a threshold), and the spread; a ranked table, a recommendation, and plots.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import gymnasium as gym
import linguafluid.sim.envs  # noqa: F401  (registers LinguaFluid ids)
import numpy as np
import yaml
from linguafluid.trainer.config import TaskConfig, TemplateConfig
from linguafluid.trainer.evaluate import semantic_rewards
from linguafluid.trainer.reward import RewardClient
from linguafluid.trainer.templates import StateTemplate
from linguafluid.trainer.transforms import GoalBaselineProjection, MinMaxBetweenAnchors, RawCosine, RewardTransform
from scipy.stats import kendalltau, spearmanr

DEFAULT_BASELINE = "A description of the state of the system"


@dataclass
class StateSample:
    obs: np.ndarray
    info: dict[str, Any]
    physical: float
    policy: str


def collect_states(
    config: TaskConfig,
    count: int,
    *,
    policies: tuple[str, ...] = ("random", "zero"),
    run: Path | None = None,
    seed: int = 0,
) -> list[StateSample]:
    """About `count` states, shared among the policies, from seeded episodes."""
    env = gym.make(config.env.id, **config.env.kwargs)
    env.action_space.seed(seed)
    actors: dict[str, Any] = {
        "random": lambda obs: env.action_space.sample(),
        "zero": lambda obs: np.zeros(env.action_space.shape, dtype=env.action_space.dtype),
    }
    chosen = list(policies)
    if run is not None:
        from stable_baselines3 import PPO

        model = PPO.load(run / "model.zip", device="cpu")
        actors["trained"] = lambda obs: model.predict(obs, deterministic=True)[0]
        chosen.append("trained")
    samples: list[StateSample] = []
    per_policy = math.ceil(count / len(chosen))
    episode = 0
    try:
        for policy in chosen:
            collected = 0
            while collected < per_policy:
                obs, _ = env.reset(seed=seed + episode)
                episode += 1
                done = False
                while not done and collected < per_policy:
                    obs, reward, terminated, truncated, info = env.step(actors[policy](obs))
                    samples.append(StateSample(np.asarray(obs), info, float(reward), policy))
                    collected += 1
                    done = terminated or truncated
    finally:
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
class Candidate:
    model: str
    goal: str
    template: str
    transform: str
    analysis: Analysis
    physical: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    semantic: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))

    def summary(self) -> dict[str, Any]:
        return {
            "model": self.model,
            "goal": self.goal,
            "template": self.template,
            "transform": self.transform,
            "analysis": asdict(self.analysis),
        }

    def score(self) -> tuple[float, float, int]:
        tau = self.analysis.kendall_tau
        return (
            -1.0 if math.isnan(tau) else tau,
            -self.analysis.monotonicity_violations,
            -len(self.analysis.flat_ranges),
        )


def transforms_for(samples: list[StateSample], template: StateTemplate, baseline: str) -> list[RewardTransform]:
    best = max(samples, key=lambda s: s.physical)
    worst = min(samples, key=lambda s: s.physical)
    anchors = MinMaxBetweenAnchors(template.describe(best.obs, best.info), template.describe(worst.obs, worst.info))
    return [RawCosine(), anchors, GoalBaselineProjection(baseline, alpha=0.5)]


def load_templates(config: TaskConfig, path: Path | None) -> dict[str, StateTemplate]:
    if path is None:
        return {"config": config.template.build()}
    raw = yaml.safe_load(path.read_text())
    if not isinstance(raw, dict) or not raw:
        raise ValueError(f"{path}: expected a mapping of template name -> template (format, quantities, labels)")
    return {name: TemplateConfig.model_validate(spec).build() for name, spec in raw.items()}


def load_goals(config: TaskConfig, path: Path | None) -> list[str]:
    if path is None:
        return [config.goal]
    goals = [line.strip() for line in path.read_text().splitlines() if line.strip() and not line.startswith("#")]
    if not goals:
        raise ValueError(f"{path} holds no goal sentences (one per line)")
    return goals


def evaluate_prompts(
    config: TaskConfig,
    *,
    embedder_url: str | None,
    models: list[str | None],
    goals: list[str],
    templates: dict[str, StateTemplate],
    samples: list[StateSample],
    baseline: str = DEFAULT_BASELINE,
    flat_fraction: float = 0.01,
) -> list[Candidate]:
    physical = np.array([s.physical for s in samples])
    candidates = []
    for model in models:
        client = RewardClient.from_config(config.embedder.model_copy(update={"model": model}), url=embedder_url)
        try:
            for template_name, template in templates.items():
                descriptions = [template.describe(s.obs, s.info) for s in samples]
                distinct = sorted(set(descriptions))
                index = {text: i for i, text in enumerate(distinct)}
                for goal in goals:
                    for transform in transforms_for(samples, template, baseline):
                        scores = semantic_rewards(client, goal, distinct, transform)
                        semantic = scores[[index[d] for d in descriptions]]
                        analysis = analyse(physical, semantic, flat_fraction=flat_fraction)
                        analysis.distinct_sentences = len(distinct)
                        name = client.served_model or model or "default"
                        candidates.append(
                            Candidate(name, goal, template_name, transform.name, analysis, physical, semantic)
                        )
        finally:
            client.close()
    return sorted(candidates, key=Candidate.score, reverse=True)


def _fmt(value: float) -> str:
    return "n/a" if math.isnan(value) else f"{value:.3f}"


def report_markdown(config: TaskConfig, candidates: list[Candidate], samples: list[StateSample]) -> str:
    policies = sorted({s.policy for s in samples})
    lines = [
        f"# Prompt lab: {config.task}",
        "",
        f"{len(samples)} states from {', '.join(policies)} rollouts; physical metric: the env's reward.",
        "",
        "| rank | model | goal | template | transform | tau | rho | violations | flat ranges | spread | sentences |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for rank, c in enumerate(candidates, 1):
        a = c.analysis
        flat = "; ".join(f"[{lo:.2f}, {hi:.2f}]" for lo, hi in a.flat_ranges) or "none"
        lines.append(
            f"| {rank} | {c.model} | {c.goal} | {c.template} | {c.transform} | {_fmt(a.kendall_tau)} | "
            f"{_fmt(a.spearman_rho)} | {a.monotonicity_violations:.0%} | {flat} | {a.spread:.4f} | "
            f"{a.distinct_sentences} |"
        )
    best = candidates[0]
    lines += [
        "",
        "## Recommendation",
        "",
        f'Use model `{best.model}`, goal "{best.goal}", template '
        f"`{best.template}` with the `{best.transform}` transform (tau {_fmt(best.analysis.kendall_tau)}).",
    ]
    if best.analysis.flat_ranges:
        lines.append("Its flat ranges give PPO no signal there: consider finer bins or numbers in the sentence.")
    if not math.isnan(best.analysis.kendall_tau) and best.analysis.kendall_tau < 0.3:
        lines.append("Even the best candidate ranks states poorly (tau < 0.3): rewrite the template first.")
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
    (out / "report.json").write_text(json.dumps(record, indent=2, allow_nan=True))
    if plots:
        from linguafluid.trainer.plots import plot_prompt_candidates

        plot_prompt_candidates(candidates, out / "relationships.png")
    return out
