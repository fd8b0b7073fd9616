"""`evaluate RUN`: seeded rollouts of a trained policy, scored on the physical metric and the semantic reward, with
the zero-action and random-action returns beside it (`baselines` in eval.json).

Per rollout: the physical episode return, and Kendall tau and Spearman rho between the per-step semantic and
physical rewards (positive when the semantic reward rises with the physical one). Writes eval.json, eval.md (the
run's table row), the rollout and scatter plots, and final-frame.png: the task's picture of the first rollout's
last state (the cylinder's vorticity under the policy, Burgers' space-time field, the pendulum).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from linguafluid.sim.frames import png
from linguafluid.sim.trace import RolloutTrace
from linguafluid.spec.correlation import mean_defined, rank_correlations
from linguafluid.spec.scorer import SpecScorer
from linguafluid.trainer.config import load_config
from linguafluid.trainer.envs import make_env
from linguafluid.trainer.normalization import STATISTICS_FILE, NormalizedPolicy
from linguafluid.trainer.records import EvalRecord, RunRecord
from linguafluid.trainer.reward import scorer_from_config
from linguafluid.trainer.tables import markdown_row
from linguafluid.trainer.vecenvs.unit_actions import UnitActionWrapper, box_to_unit
from stable_baselines3 import PPO
from tqdm import tqdm

log = logging.getLogger("linguafluid.trainer")


def load_policy(path: Path) -> PPO | NormalizedPolicy:
    """A saved policy, for inference only: whatever rollout buffer it was trained with is replaced by SB3's plain
    one (files written before the reward source was left out of saves name a buffer class that needs it). A run
    that normalized its observations (`ppo.normalize`) has its statistics beside the model: they are applied."""
    model = PPO.load(path, device="cpu", custom_objects={"rollout_buffer_class": None, "rollout_buffer_kwargs": {}})
    statistics = path.parent / STATISTICS_FILE
    return NormalizedPolicy(model, statistics) if statistics.exists() else model


@dataclass(frozen=True)
class Step:
    """What one action led to: the action as given, then what the env returned."""

    action: Any
    obs: np.ndarray
    reward: float
    info: dict[str, Any]
    terminated: bool = False  # the episode ended here before its time limit (on failure, or on success)


def episode_steps(env: gym.Env, act: Callable[[Any], Any], seed: int) -> Iterator[Step]:
    """One seeded episode, step by step, `act(obs)` choosing each action: the one rollout loop, for evaluation and
    for the prompt lab's state samples alike (stop iterating to end an episode early)."""
    obs, _ = env.reset(seed=seed)
    done = False
    while not done:
        action = act(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        yield Step(action, np.asarray(obs), float(reward), info, bool(terminated))
        done = terminated or truncated


def env_action(env: gym.Env, action: Any) -> Any:
    """An action as the policy gave it, in the env's own units (what a template's `action` reads)."""
    return env.action(action) if isinstance(env, UnitActionWrapper) else action


def rollout(
    model: PPO | NormalizedPolicy, env: gym.Env, seed: int, frame: Callable[[gym.Env], Any] | None = None
) -> RolloutTrace:
    """One deterministic episode: observations, actions (in the env's units), physical rewards and the infos
    after each step; with `frame`, also the picture it draws of the last state (`final_frame`)."""
    trace = RolloutTrace()
    for step in episode_steps(env, lambda obs: model.predict(obs, deterministic=True)[0], seed):
        trace.terminated = step.terminated
        trace.obs.append(step.obs)
        trace.action.append(np.asarray(env_action(env, step.action)))
        trace.physical.append(step.reward)
        trace.info.append(step.info)
    if frame is not None:
        try:
            trace.final_frame = frame(env)
        except Exception as error:  # a picture is a nicety: an env that cannot draw (no render(), no GL) has none
            reason = f"{type(error).__name__}: {error}" if str(error) else type(error).__name__
            log.info("no frame for this env (%s): the plots show none", reason)
    return trace


BASELINE_EPISODES = 20  # the zero- and random-action returns' episodes (the policy's first seeds)


def baseline_returns(env: gym.Env, seed_base: int, episodes: int) -> dict[str, float]:
    """Mean physical returns of what every user compares a policy with, on the policy's first seeds: `zero`, the
    zero action (where the action box holds it), and `random`, uniform actions from the action space."""
    space = env.env_space if isinstance(env, UnitActionWrapper) else env.action_space
    actors: dict[str, Callable[[Any], Any]] = {}
    if isinstance(space, gym.spaces.Box) and np.all(space.low <= 0) and np.all(space.high >= 0):
        zero = np.zeros(space.shape, dtype=space.dtype)
        zero = box_to_unit(zero, space) if isinstance(env, UnitActionWrapper) else zero
        actors["zero"] = lambda obs: zero
    env.action_space.seed(seed_base)
    actors["random"] = lambda obs: env.action_space.sample()
    return {
        name: float(np.mean([sum(s.reward for s in episode_steps(env, act, seed_base + k)) for k in range(episodes)]))
        for name, act in actors.items()
    }


def semantic_rewards(trace: RolloutTrace, scorer: SpecScorer) -> tuple[np.ndarray, list[str]]:
    """The spec's reward of each step of a rollout's trace, and the sentence of each post-step state (a
    gymnasium env's observation after the last step is the terminal state itself)."""
    return scorer.score(trace.obs, trace.info, actions=trace.action)


def evaluate(
    run_dir: Path,
    *,
    episodes: int | None = None,
    embedder_url: str | None = None,
    seed_base: int = 10_000,
    env_overrides: dict[str, Any] | None = None,
    baselines: bool = True,
    plots: bool = True,
) -> dict[str, Any]:
    """Seeded rollouts of the run's policy. env_overrides (e.g. {"xi0": 6.0}: the cylinder from a warm-up it never
    trained from) change the env's make arguments; such an evaluation is saved as eval-<key>-<value>.json/.md with
    its plots in plots/<key>-<value>/, next to the plain one. Without `baselines` the zero- and random-action
    returns are not measured (None in eval.json), and without `plots` none are drawn: a score that only ranks
    policies (`prompts propose --refine`'s fitness, taken at every rung) needs neither, and they are the same
    episodes every time."""
    config = load_config(run_dir / "config.yaml")
    meta = RunRecord.read(run_dir)
    model = load_policy(run_dir / "model.zip")
    overrides = dict(env_overrides or {})
    env = make_env(config, **config.sim_task.frame_kwargs(config.env.id), **overrides)
    name = "-".join(f"{key}-{value}" for key, value in sorted(overrides.items()))
    # a config without a semantic reward (`train --env-id ID --reward physical`) is scored on its physical reward only
    scorer = (
        scorer_from_config(config.reward_spec(), config.embedder, url=embedder_url) if config.has_reward_spec else None
    )
    count = episodes or config.eval_episodes
    returns, semantic_returns, taus, rhos, terminated = [], [], [], [], []
    first: RolloutTrace | None = None
    draw = config.sim_task.frame if plots else None  # only the first rollout's last state is drawn
    try:
        for episode in tqdm(range(count), desc=f"evaluating {run_dir.name}", unit="episode", disable=None):
            trace = rollout(model, env, seed_base + episode, draw if first is None else None)
            physical = np.asarray(trace.physical)
            if scorer is not None:
                semantic, descriptions = semantic_rewards(trace, scorer)
                tau, rho = rank_correlations(semantic, physical)
            else:
                semantic, descriptions, tau, rho = np.full(len(physical), np.nan), [], np.nan, np.nan
            returns.append(float(physical.sum()))
            terminated.append(trace.terminated)
            semantic_returns.append(float(semantic.sum()))
            taus.append(tau)
            rhos.append(rho)
            if first is None:
                first = replace(trace, semantic=semantic, descriptions=descriptions)
        measured = baseline_returns(env, seed_base, min(count, BASELINE_EPISODES)) if baselines else None
    finally:
        env.close()
        if scorer is not None:
            scorer.service.close()
    record = EvalRecord(
        run=run_dir.name,
        task=config.task,
        reward=meta.reward,
        seed=meta.seed,
        timesteps=meta.timesteps,
        episodes=count,
        env_overrides=overrides,
        physical_return_mean=float(np.mean(returns)),
        physical_return_std=float(np.std(returns)),
        semantic_return_mean=float(np.mean(semantic_returns)) if scorer is not None else None,
        baselines=measured,
        kendall_tau_mean=mean_defined(taus),
        spearman_rho_mean=mean_defined(rhos),
        kendall_tau_first_rollout=taus[0],
        spearman_rho_first_rollout=rhos[0],
        rollouts_without_ranking=int(np.isnan(taus).sum()),
        returns=returns,
        terminated=terminated,
        kendall_tau=[*taus],
        spearman_rho=[*rhos],
    )
    stem = f"eval-{name}" if name else "eval"
    record.write(run_dir / f"{stem}.json")
    result = record.model_dump()
    (run_dir / f"{stem}.md").write_text(markdown_row(result) + "\n")
    if first is not None and plots:
        from linguafluid.trainer.plots import plot_rollout, plot_scatter

        plot_dir = run_dir / "plots" / name if name else run_dir / "plots"
        plot_rollout(config.task, first, plot_dir)
        if scorer is not None and first.semantic is not None:
            plot_scatter(first.semantic, np.asarray(first.physical), taus[0], rhos[0], plot_dir)
        if first.final_frame is not None:
            (plot_dir / "final-frame.png").write_bytes(png(first.final_frame))
    return result
