"""`prompts propose`: reward specs for any Gymnasium env from a goal sentence and named quantities, judged and
ranked by the embedder (`POST /v1/proposals`, which builds them with `linguafluid.spec.proposals`), the winner
written as a config ready for `train`.

This side does what only it can: it makes the env. The states come from seeded rollouts of a random and a
held-random policy (`sampling.rollout_states`), and of any trained policy given (`policies`: the states a
controller reaches, which random play does not): all of them tell how the env terminates
(`judging.termination_of`), an even subsample of them (every terminal state kept) is what the candidates are judged
on. The proxy reward is the env's own, or an expression over obs/info/action; where the env's own is constant
before termination (Acrobot's -1 a step, CartPole's +1) it ranks nothing, and the quantities' distance to their
targets stands in for it (`target_distance`), said in the report. The service gets the judged states and the proxy,
and answers the ranked candidates: one path for the command and for any client of `/v1/proposals`.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from linguafluid.client import RewardClient
from linguafluid.client.replicas import RewardRequestError
from linguafluid.proto.rest import ProposalRecord
from linguafluid.sim.tasks import task_for
from linguafluid.spec.judging import termination_of
from linguafluid.spec.quantities import ProposalError, Quantity, observation_quantities, quantity_values
from linguafluid.spec.reward_spec import MAX_SENTENCE_CHARS
from linguafluid.spec.templates import StateTemplate, TemplateError
from linguafluid.spec.weighted import goals_of, shift_of, spec_text
from linguafluid.trainer.config import ConfigError, TaskConfig, config_of_spec, load_config
from linguafluid.trainer.prompts.sampling import StateSample, collect_states, rollout_states
from linguafluid.trainer.records import write_json

TERMINATION_CHOICES = ("auto", "failure", "success", "none")


@dataclass
class ProposalRun:
    """What `propose` did: the ranked candidates, the set they came from, and the run's figures."""

    env_id: str
    proxy: str  # what the candidates were ranked against
    ranked: list[ProposalRecord]  # best first, as the service ranked them
    goal: str
    quantities: list[Quantity]
    termination: str | None  # "failure", "success" or None: how the env ends an episode early
    physical: np.ndarray  # the proxy reward of each judged state
    unexplained_by_quantities: float
    rollout_steps: int
    judged_states: int
    terminations_seen: int
    termination_source: str  # "detected", "declared" or "never seen"
    seconds: float
    sentences_embedded: int
    state_sources: dict[str, int] = field(default_factory=dict)  # rollout states by the policy that reached them
    non_finite_states: int = 0  # rollout states left out of judging: a number in them is NaN or infinite


def sampled_for_judging(samples: list[StateSample], count: int) -> list[StateSample]:
    """About `count` of the samples, evenly spaced, and the terminal ones (success states matter), at most a quarter
    of `count` more of them, evenly spaced too (an env that fails often ends thousands of episodes)."""
    if len(samples) <= count:
        return samples
    picked = set(_evenly(len(samples), count))
    ended = [i for i, s in enumerate(samples) if s.terminated]
    picked |= {ended[i] for i in _evenly(len(ended), max(count // 4, 1))}
    return [samples[i] for i in sorted(picked)]


def _evenly(size: int, count: int) -> list[int]:
    """`count` indices of `size`, evenly spaced (all of them where there are fewer)."""
    if size <= count:
        return list(range(size))
    return np.linspace(0, size - 1, count).round().astype(int).tolist()


def proxy_rewards(
    samples: list[StateSample], expression: str | None, quantities: list[Quantity]
) -> tuple[np.ndarray, str]:
    """What the candidates are ranked against, and its name: `expression` over each sample's obs/info (the
    template grammar), else the env's own reward, else (where that is constant before termination and the
    quantities have targets) minus their summed distance to the targets, each in units of its spread."""
    if expression is not None:
        try:
            template = StateTemplate("{proxy}", {"proxy": expression})
            values = [template.values(s.obs, s.info, s.action)["proxy"] for s in samples]
        except TemplateError as error:
            raise ConfigError(f"--proxy: {error}") from None
        return np.array(values, dtype=np.float64), f"the expression {expression}"
    own = np.array([s.physical for s in samples], dtype=np.float64)
    ongoing = own[~np.array([s.terminated for s in samples])]
    targeted = [q for q in quantities if q.target is not None]
    if ongoing.size and np.ptp(ongoing) == 0 and targeted:
        return target_distance(samples, targeted), (
            f"minus the distance to the targets: the env's own reward is {ongoing[0]:g} at every step before "
            "termination and ranks nothing"
        )
    return own, "the env's own reward"


def target_distance(samples: list[StateSample], quantities: list[Quantity]) -> np.ndarray:
    """-sum_i |q_i - target_i| / std(q_i) over the samples: 0 at the targets, lower the farther."""
    values = quantity_values(quantities, _observations(samples), [_numeric(s.info) for s in samples], _actions(samples))
    targets = np.array([q.target for q in quantities], dtype=np.float64)
    spread = np.where(values.std(axis=0) > 0, values.std(axis=0), 1.0)
    return -np.sum(np.abs(values - targets) / spread, axis=1)


def check_goal(goal: str) -> None:
    """The goal sentence, checked before any work: one line naming the fault."""
    if not goal.strip():
        raise ConfigError("--goal is empty: say in a sentence what the state should be (e.g. 'The pole is upright')")
    if len(goal) > MAX_SENTENCE_CHARS:
        raise ConfigError(f"--goal has {len(goal):,} characters; a goal sentence has at most {MAX_SENTENCE_CHARS:,}")


def check_quantities_on_one_step(
    make: Callable[[], Any], quantities: list[Quantity], proxy: str | None, seed: int
) -> None:
    """Each quantity (and the proxy) evaluated on the state after one random step, before thousands of steps are
    rolled out: a malformed expression, an unknown info key or a vector where a number belongs is one line now."""
    probe = rollout_states(make, 1, policies=("random",), seed=seed)[:1]
    try:
        quantity_values(quantities, _observations(probe), [_numeric(s.info) for s in probe], _actions(probe))
    except (ProposalError, TemplateError) as error:
        raise ConfigError(
            f"{error} (on the state after one step; docs/own-task.md#quantities has the grammar)"
        ) from None
    if proxy is not None:
        proxy_rewards(probe, proxy, quantities)


def propose(
    env_id: str,
    goal: str,
    quantities: list[Quantity],
    *,
    client: RewardClient,
    imports: list[str] | None = None,
    env_kwargs: dict[str, Any] | None = None,
    rollout_steps: int = 12000,
    states: int = 600,
    seed: int = 0,
    termination: str = "auto",
    proxy: str | None = None,
    model: str | None = None,
    policies: list[Path] | None = None,
) -> ProposalRun:
    """Sample `env_id`'s states and have the service (`client.propose`, `POST /v1/proposals`) build, judge and rank
    the candidates for `goal` and `quantities` (obs[i] where none) on them; nothing is registered.
    `termination`: "auto" (read off the rollouts), "failure", "success" or "none". `policies`: run folders of
    policies trained on this env, whose states join the random and held-random ones, an equal share each: words
    are then placed and judged on the states a trained policy reaches too."""
    started = time.perf_counter()
    check_goal(goal)
    try:
        task = task_for(None, env_id, imports or [])
    except ValueError as error:
        raise ConfigError(str(error)) from None
    kwargs = dict(env_kwargs or {})
    check_quantities_on_one_step(lambda: task.make(**kwargs), quantities, proxy, seed)
    runs = [_trained_on(run, task.env_id) for run in policies or []]
    share = rollout_steps // (2 + len(runs))  # each policy's states: random, held, and each trained one
    samples = rollout_states(lambda: task.make(**kwargs), 2 * share, policies=("random", "held"), seed=seed)
    for run, config in runs:
        samples += collect_states(config, share, policies=(), run=run, seed=seed)
    all_rewards = np.array([s.physical for s in samples])
    all_terminated = np.array([s.terminated for s in samples])
    detected = termination_of(all_rewards, all_terminated)
    if termination == "auto":
        kind, source = detected, ("detected" if detected else "never seen")
    else:
        kind, source = (None if termination == "none" else termination), "declared"
    finite = [sample for sample in samples if _finite(sample)]
    judged = sampled_for_judging(finite, states)
    observations = _observations(judged)
    infos = [_numeric(s.info) for s in judged]
    actions = _actions(judged)
    named = quantities  # sent as given: the service names obs[i] itself where none are
    quantities = quantities or observation_quantities(observations.shape[1])
    try:
        physical, proxy_name = proxy_rewards(judged, proxy, quantities)
    except ProposalError as error:
        raise ConfigError(str(error)) from None
    try:
        answer = client.propose(
            goal,
            named,
            observations,
            physical,
            infos=infos,
            actions=actions,
            termination=kind,
            terminal=[s.terminated for s in judged],
            model=model,
        )
    except RewardRequestError as error:
        raise ConfigError(f"the embedder did not judge the proposals: {error}") from None
    return ProposalRun(
        env_id=task.env_id,
        proxy=proxy_name,
        ranked=answer.proposals,
        goal=goal,
        quantities=quantities,
        termination=kind,
        physical=physical,
        unexplained_by_quantities=answer.unexplained_by_quantities,
        rollout_steps=len(samples),
        judged_states=len(judged),
        terminations_seen=int(all_terminated.sum()),
        termination_source=source,
        seconds=time.perf_counter() - started,
        sentences_embedded=answer.distinct_sentences,
        state_sources=dict(Counter(s.policy for s in samples)),
        non_finite_states=len(samples) - len(finite),
    )


def _trained_on(run: Path, env_id: str) -> tuple[Path, TaskConfig]:
    """A run folder and its config, checked: a trained policy of `env_id` (one line naming what is wrong)."""
    if not (run / "model.zip").is_file() or not (run / "config.yaml").is_file():
        raise ConfigError(f"--policy {run}: not a run folder (no model.zip and config.yaml in it)")
    config = load_config(run / "config.yaml")
    if config.env.id != env_id:
        raise ConfigError(f"--policy {run}: a policy of {config.env.id}, not of {env_id}")
    return run, config


def _finite(sample: StateSample) -> bool:
    """Whether a state's observation, the numbers of its info and its reward are all finite: a PDE that random
    play drives to overflow (controlgym's Fisher) leaves states no reward can be judged on."""
    numbers = [np.asarray(sample.obs, dtype=np.float64), np.asarray(sample.physical, dtype=np.float64)]
    numbers += [np.asarray(value, dtype=np.float64) for value in _numeric(sample.info).values()]
    return all(np.isfinite(values).all() for values in numbers)


def _flat_rows(values: list[Any]) -> np.ndarray:
    return np.array([np.asarray(value, dtype=np.float64).ravel() for value in values])


def _observations(samples: list[StateSample]) -> np.ndarray:
    return _flat_rows([s.obs for s in samples])


def _actions(samples: list[StateSample]) -> np.ndarray:
    """The action that reached each sample, in the env's units, flat (a Discrete action as [a])."""
    return _flat_rows([s.action for s in samples])


def _numeric(info: dict[str, Any]) -> dict[str, Any]:
    """The numbers of a step's info (what a template can read): nested or non-numeric entries dropped."""
    kept: dict[str, Any] = {}
    for key, value in info.items():
        if isinstance(value, bool | int | float | np.number):
            kept[key] = float(value)
        elif isinstance(value, np.ndarray) and value.dtype.kind in "fiub":
            kept[key] = value.astype(np.float64)
    return kept


def candidate_config(run: ProposalRun, imports: list[str], env_kwargs: dict[str, Any], rank: int = 1) -> dict[str, Any]:
    """The candidate of rank `rank` (1: the winner) as a task config for `linguafluid train --config`: its spec as
    written, labelled "proposal #<rank>" for the results table (`config.config_of_spec`)."""
    spec = run.ranked[rank - 1].spec
    return config_of_spec(run.env_id, spec, imports=imports, env_kwargs=env_kwargs, label=f"proposal #{rank}")


def write_proposals(
    out: Path, run: ProposalRun, imports: list[str], env_kwargs: dict[str, Any], every: bool = False
) -> Path:
    """out/report.md (the ranked table), out/proposals.json (every candidate) and out/config.yaml (the winner);
    with `every`, each candidate's config too, as out/configs/rank-NN.yaml."""
    out.mkdir(parents=True, exist_ok=True)
    _write_config(out / "config.yaml", run, imports, env_kwargs, 1)
    if every:
        (out / "configs").mkdir(exist_ok=True)
        for position in range(1, len(run.ranked) + 1):
            _write_config(out / "configs" / f"rank-{position:02d}.yaml", run, imports, env_kwargs, position)
    write_json(out / "proposals.json", proposals_summary(run))
    (out / "report.md").write_text(report_markdown(run))
    return out


def _write_config(path: Path, run: ProposalRun, imports: list[str], env_kwargs: dict[str, Any], rank: int) -> None:
    candidate = run.ranked[rank - 1]
    verdict = candidate.verdict
    header = (
        f"# Proposed by `linguafluid prompts propose` for {run.env_id}: rank {rank} of {len(run.ranked)} candidates\n"
        f"# ({candidate.name}; verdict {verdict}).\n"
        f"# Train it: linguafluid train --config {path} --local\n"
    )
    config = candidate_config(run, imports, env_kwargs, rank)
    path.write_text(header + yaml.safe_dump(config, sort_keys=False, width=120))


def proposals_summary(run: ProposalRun) -> dict[str, Any]:
    return {
        "env_id": run.env_id,
        "goal": run.goal,
        "quantities": [q.__dict__ for q in run.quantities],
        "termination": run.termination,
        "termination_source": run.termination_source,
        "proxy": run.proxy,
        "terminations_seen": run.terminations_seen,
        "rollout_steps": run.rollout_steps,
        "state_sources": run.state_sources,
        "non_finite_states": run.non_finite_states,
        "judged_states": run.judged_states,
        "unexplained_by_quantities": run.unexplained_by_quantities,
        "seconds": run.seconds,
        "sentences_embedded": run.sentences_embedded,
        "proposals": [_record(c) for c in run.ranked],
    }


def _record(candidate: ProposalRecord) -> dict[str, Any]:
    """A candidate as proposals.json holds it: its spec without the fields it leaves unset."""
    return {**candidate.model_dump(), "spec": candidate.spec.model_dump(exclude_none=True)}


def report_markdown(run: ProposalRun) -> str:
    ending = {
        "failure": "on failure: no proposal scores below 0 (ending early must not pay)",
        "success": "on success: no proposal scores above 0 before success (waiting must not pay)",
        None: "never, as far as the rollouts show: no sign rule applies",
    }[run.termination]
    lines = [
        f"# Proposals for {run.env_id}",
        "",
        f'Goal: "{run.goal}". Quantities: {", ".join(_quantity_text(q) for q in run.quantities)}.',
        f"{run.rollout_steps} rollout steps ({_sources_text(run.state_sources)}), {run.terminations_seen} of them "
        f"ending an episode early; termination {run.termination_source}: the env ends an episode {ending}.",
        f"{len(run.ranked)} candidates judged on {run.judged_states} states in {run.seconds:.0f} s "
        f"({run.sentences_embedded} distinct sentences), ranked against {run.proxy}.",
        *(
            [f"{run.non_finite_states} rollout states held a NaN or an infinity and were left out of judging."]
            if run.non_finite_states
            else []
        ),
        f"The quantities leave {run.unexplained_by_quantities:.0%} of the proxy reward's variance unexplained "
        "(a least-squares fit on each quantity and its square): what the env charges for beyond them, no words "
        "built on them can reward.",
        "",
        "| rank | candidate | verdict | tau-a | tau | rho | shift | distinct sentences | unexplained by the words |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for candidate in run.ranked:
        s = candidate.model_dump()
        tau_a, tau, rho = (_figure(s[key]) for key in ("kendall_tau_a", "kendall_tau", "spearman_rho"))
        lines.append(
            f"| {s['rank']} | {s['name']} | {s['verdict']} | {tau_a} | {tau} | {rho} | "
            f"{shift_of(candidate.spec):+g} | "
            f"{s['distinct_sentences']} | {s['unexplained_by_words']:.0%} |"
        )
    if np.ptp(run.physical) == 0:
        lines += [
            "",
            f"**The proxy ({run.proxy}) is the same for every judged state: nothing ranks the candidates.** Name "
            "quantities with targets, or give `--proxy EXPR`.",
        ]
    best = run.ranked[0]
    lines += ["", f"Winner: {best.name}: {spec_text(best.spec)}."]
    if best.reasons:
        lines += ["", "Its failed checks:", *(f"- {reason}" for reason in best.reasons)]
    lines += _goal_note(run)
    return "\n".join(lines) + "\n"


def _goal_note(run: ProposalRun) -> list[str]:
    """Why the winner's goal sentence is not the user's, where it is not: the best candidate with the user's goal
    and what the winner beat it on."""
    best = run.ranked[0]
    if goals_of(best.spec) == [run.goal]:
        return ["", "The winner keeps your goal sentence."]
    theirs = " and ".join(f'"{goal}"' for goal in goals_of(best.spec))
    yours = next((c for c in run.ranked if goals_of(c.spec) == [run.goal]), None)
    if yours is None:
        return ["", f"No candidate kept your goal sentence; the winner's is {theirs}."]
    return [
        "",
        f"The winner's goal is its own words ({theirs}), not yours: the best candidate with your goal, "
        f"{yours.name}, ranks {yours.rank} (verdict {yours.verdict}, tau-a {_figure(yours.kendall_tau_a)} against "
        f"the winner's {_figure(best.kendall_tau_a)}). `--every` writes it as configs/rank-{yours.rank:02d}.yaml.",
    ]


def _sources_text(sources: dict[str, int]) -> str:
    names = {"random": "random actions", "held": "held-random actions", "trained": "a trained policy"}
    return ", ".join(f"{count} by {names.get(policy, policy)}" for policy, count in sources.items())


def _figure(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.2f}"


def _quantity_text(quantity: Quantity) -> str:
    target = f" (target {quantity.target:g})" if quantity.target is not None else ""
    return f"{quantity.name} = {quantity.expression}{target}"
