"""The `prompts` commands: `prompts --config FILE` (judge a config's reward) and `prompts propose` (write rewards,
and with `--refine` choose among them by short training), from their parsed command lines."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from linguafluid.spec.weighted import goals_of
from linguafluid.trainer.config import ConfigError, EmbedderClientConfig

if TYPE_CHECKING:
    from linguafluid.trainer.prompts.trials import RefineSettings


def judge_command(args: argparse.Namespace) -> None:
    """`linguafluid prompts --config FILE`: every candidate of a config judged on the same states, the report."""
    from datetime import UTC, datetime

    from linguafluid.trainer.config import load_config
    from linguafluid.trainer.envs import make_env
    from linguafluid.trainer.prompts import (
        ROLLOUT_POLICIES,
        box_samples,
        collect_states,
        cross_candidates,
        evaluate_candidates,
        load_candidates,
        load_goals,
        load_templates,
        write_report,
        zero_action,
    )

    config = load_config(args.config)
    if args.candidates:
        specs = load_candidates(args.candidates)
    else:
        models = [m.strip() for m in args.models.split(",")] if args.models else [config.embedder.model]
        specs = cross_candidates(config, models, load_goals(config, args.goals), load_templates(config, args.templates))
    box = config.sim_task.state_box
    samples = []
    if box is not None and args.grid > 1:
        # the grid's states are taken as reached by the zero action, for a template that reads the action (only
        # then is an env made to learn its action space: the cylinder's costs seconds)
        at_rest = None
        if any(spec.reward_spec().template.build().reads_action for spec in specs):
            env = make_env(config)
            at_rest = zero_action(env.action_space)
            env.close()
        samples = box_samples(box, args.grid, at_rest)
    # a task that is not ours has no box: held-random actions reach further, and show how its episodes end
    policies = (*ROLLOUT_POLICIES, "held") if config.sim_task.derived else ROLLOUT_POLICIES
    runs = list(args.policies)  # --policy / --states-from: each trained policy's states, a share like each policy's
    first = runs[0] if runs else None
    samples += collect_states(config, args.states, policies=policies, run=first, seed=args.seed)
    share = args.states // (len(policies) + 1)
    for run in runs[1:]:
        samples += collect_states(config, share, policies=(), run=run, seed=args.seed)
    counted = collect_states(config, args.sentence_steps, seed=args.seed + 1) if args.sentence_steps else None
    candidates = evaluate_candidates(config, specs, samples, embedder_url=args.embedder_url, sentence_samples=counted)
    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
    out = write_report(args.out or Path("prompts") / f"{config.task}__{stamp}", config, candidates, samples)
    print((out / "report.md").read_text())
    print(f"report, JSON and plots in {out}")


def propose_command(args: argparse.Namespace) -> None:
    """`linguafluid prompts propose`: the ranked proposals, or with `--refine` the refined ones, written to --out."""
    from datetime import UTC, datetime

    from linguafluid.sim.tasks import derived_task_name, parse_make_argument
    from linguafluid.spec.quantities import ProposalError, parse_quantity
    from linguafluid.trainer.config import load_config
    from linguafluid.trainer.prompts.proposal_files import write_proposals
    from linguafluid.trainer.prompts.propose import ProposalRun, propose
    from linguafluid.trainer.prompts.refine import refine
    from linguafluid.trainer.reward import client_from_config

    try:
        quantities = [parse_quantity(text) for text in args.quantity]
        env_kwargs = dict(parse_make_argument(item) for item in args.env)
    except ValueError as error:
        raise ConfigError(str(error)) from None
    client = client_from_config(EmbedderClientConfig(model=args.model, timeout_s=600.0), url=args.embedder_url)

    def propose_with(policies: list[Path]) -> ProposalRun:
        return propose(
            args.env_id,
            args.goal,
            quantities,
            client=client,
            imports=args.imports,
            env_kwargs=env_kwargs,
            rollout_steps=args.rollout_steps,
            states=args.states,
            seed=args.seed,
            termination=args.termination,
            proxy=args.proxy,
            model=args.model,
            info_numbers=args.info_numbers,
            policies=[*args.policies, *policies],
        )

    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
    out = args.out or Path("prompts") / f"{derived_task_name(args.env_id)}__proposals__{stamp}"
    try:
        if args.refine:
            settings = refine_settings(args)
            refined = refine(
                propose_with, out, settings, imports=args.imports, env_kwargs=env_kwargs, embedder_url=args.embedder_url
            )
        else:
            write_proposals(out, propose_with([]), args.imports, env_kwargs, every=args.every)
    except ProposalError as error:
        raise ConfigError(str(error)) from None
    finally:
        client.close()
    print((out / "report.md").read_text())
    config = load_config(out / "config.yaml")
    print("the winner's goal: " + " and ".join(f'"{goal}"' for goal in goals_of(config.reward_spec())))
    if args.refine:
        print(f"the winner as a config: {out / 'config.yaml'} (from {out / str(refined.winner.run)})")
        print(f"fitness by round: {out / 'plots' / 'fitness-by-round.png'}; every trial: {out / 'refine.json'}")
    else:
        print(f"the winner as a config: {out / 'config.yaml'}\nall candidates: {out / 'proposals.json'}")


def refine_settings(args: argparse.Namespace) -> RefineSettings:
    from linguafluid.trainer.prompts.trials import RefineSettings

    settings = RefineSettings(
        rounds=args.refine,
        budget=args.budget,
        rungs=args.rungs,
        keep=args.keep,
        parallel=args.parallel,
        episodes=args.episodes,
        seed=args.seed,
        seeds=args.seeds,
        storage=args.storage,
        halving=args.halving,
    )
    try:
        settings.check()
    except ValueError as error:
        raise ConfigError(str(error)) from None
    return settings
