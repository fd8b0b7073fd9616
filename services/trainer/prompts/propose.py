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
from typing import Any, Literal

import numpy as np
from linguafluid.client import RewardClient
from linguafluid.client.replicas import RewardRequestError
from linguafluid.proto.rest import ProposalRecord, ProposalResponse
from linguafluid.sim.tasks import task_for
from linguafluid.spec.judging import Termination, termination_of
from linguafluid.spec.quantities import ProposalError, Quantity, observation_quantities, quantity_values
from linguafluid.spec.reward_spec import MAX_SENTENCE_CHARS
from linguafluid.spec.templates import StateTemplate, TemplateError
from linguafluid.trainer.config import ConfigError, TaskConfig, load_config
from linguafluid.trainer.prompts.info_numbers import merged, unnamed_info_quantities
from linguafluid.trainer.prompts.sampling import StateSample, collect_states, rollout_states

TERMINATION_CHOICES = ("auto", "failure", "success", "none")


@dataclass
class ProposalRun:
    """What `propose` did: the ranked candidates, the set they came from, and the run's figures."""

    env_id: str
    proxy: str  # what the candidates were ranked against
    ranked: list[ProposalRecord]  # best first, as the service ranked them
    goal: str
    quantities: list[Quantity]
    termination: Termination | None  # how the env ends an episode early (None: it never did)
    physical: np.ndarray  # the proxy reward of each judged state
    unexplained_by_quantities: float
    rollout_steps: int
    judged_states: int
    terminations_seen: int
    termination_source: str  # "detected", "declared" or "never seen"
    seconds: float
    sentences_embedded: int
    state_sources: dict[str, int] = field(default_factory=dict)  # rollout states by the policy that reached them
    info_numbers: list[Quantity] = field(default_factory=list)  # the info's unnamed numbers proposed beside them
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
        if quantities:  # none named: obs[i] of each component, which every observation has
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
    termination: Literal["auto", "failure", "success", "none"] = "auto",
    proxy: str | None = None,
    model: str | None = None,
    policies: list[Path] | None = None,
    info_numbers: bool = True,
) -> ProposalRun:
    """Sample `env_id`'s states and have the service (`client.propose`, `POST /v1/proposals`) build, judge and rank
    the candidates for `goal` and `quantities` (obs[i] where none) on them; nothing is registered.
    `termination`: "auto" (read off the rollouts), "failure", "success" or "none". `policies`: run folders of
    policies trained on this env, whose states join the random and held-random ones, an equal share each: words
    are then placed and judged on the states a trained policy reaches too. `info_numbers`: also candidates over the
    numbers the info carries that no quantity reads (`info_numbers.unnamed_info_quantities`), ranked with the rest."""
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
        kind, source = (termination if termination != "none" else None), "declared"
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
    unnamed = unnamed_info_quantities(infos, physical, quantities) if info_numbers else []

    def proposed(over: list[Quantity]) -> ProposalResponse:
        try:
            return client.propose(
                goal,
                over,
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

    answer = proposed(named)
    ranked, embedded = answer.proposals, answer.distinct_sentences
    if unnamed:
        more = proposed(unnamed)
        ranked, embedded = merged(answer, more), embedded + more.distinct_sentences
    return ProposalRun(
        env_id=task.env_id,
        proxy=proxy_name,
        ranked=ranked,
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
        sentences_embedded=embedded,
        state_sources=dict(Counter(s.policy for s in samples)),
        info_numbers=unnamed,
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
