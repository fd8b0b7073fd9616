"""The command lines of `prompts` and `prompts propose`: their flags, and the commands they run
(`linguafluid.trainer.prompts.commands`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from linguafluid.trainer.options import add_embedder_flag


def judge(args: argparse.Namespace) -> None:
    from linguafluid.trainer.prompts.commands import judge_command

    judge_command(args)


def propose(args: argparse.Namespace) -> None:
    from linguafluid.trainer.prompts.commands import propose_command

    propose_command(args)


def add_states_from_flag(parser: argparse.ArgumentParser) -> None:
    """`--states-from RUN` (or `--policy RUN`, its first name), repeatable: trained policies whose states join the
    rollouts of `prompts --config` and of `prompts propose`."""
    parser.add_argument(
        "--policy",
        "--states-from",
        dest="policies",
        action="append",
        type=Path,
        default=[],
        metavar="RUN",
        help="a run folder of a policy trained on this env: its states join the rollouts' (repeatable)",
    )


def add_prompts_parser(sub: Any) -> argparse.ArgumentParser:
    """`prompts` (judge a config's reward and its candidates) and `prompts propose` (write them, and refine them by
    short training) under the trainer's subcommands; returns the `prompts` parser."""
    prompts_cmd = sub.add_parser(
        "prompts",
        help="judge semantic rewards (model, goal, template, transform) before training; `prompts propose` writes them",
    )
    prompts_cmd.add_argument("--config", type=Path, help="the task; its own reward is the first candidate")
    prompts_cmd.add_argument(
        "--candidates", type=Path, default=None, help="YAML list of candidates (instead of the below)"
    )
    prompts_cmd.add_argument("--models", default=None, help="comma list of served models (default: the config's)")
    prompts_cmd.add_argument("--goals", type=Path, default=None, help="file of goal sentences, one per line")
    prompts_cmd.add_argument("--templates", type=Path, default=None, help="YAML: name -> template")
    prompts_cmd.add_argument("--states", type=int, default=2000, help="rollout states to score (default 2000)")
    prompts_cmd.add_argument("--grid", type=int, default=41, help="grid points per state-box coordinate (default 41)")
    prompts_cmd.add_argument(
        "--sentence-steps",
        type=int,
        default=0,
        help="count distinct sentences over this many rollout steps (e.g. 100000; default: the scored rollouts)",
    )
    add_states_from_flag(prompts_cmd)
    prompts_cmd.add_argument("--seed", type=int, default=0)
    prompts_cmd.add_argument("--out", type=Path, default=None, help="default: prompts/<task>__<stamp>")
    add_embedder_flag(prompts_cmd)
    prompts_cmd.set_defaults(handler=judge)
    prompts_sub = prompts_cmd.add_subparsers(dest="prompts_command")
    propose_cmd = prompts_sub.add_parser(
        "propose", help="candidate specs from named quantities, judged and ranked; the winner as a config"
    )
    propose_cmd.add_argument("--env-id", required=True, help="any registered Gymnasium id, e.g. Acrobot-v1")
    propose_cmd.add_argument("--goal", required=True, help='the goal sentence, e.g. "The tip is high above the bar"')
    propose_cmd.add_argument(
        "--quantity",
        action="append",
        default=[],
        metavar="NAME=EXPR[@TARGET]",
        help="a quantity over obs/info/action in the template grammar, and the value it should reach (repeatable; "
        "default: obs[i] of each observation component, at most 6)",
    )
    propose_cmd.add_argument("--import", dest="imports", action="append", default=[], metavar="MODULE")
    propose_cmd.add_argument("--env", action="append", default=[], metavar="KEY=VALUE", help="env make argument")
    propose_cmd.add_argument(
        "--termination",
        choices=("auto", "failure", "success", "none"),
        default="auto",
        help="how the env ends an episode early (default: detected from the rollouts)",
    )
    propose_cmd.add_argument("--proxy", default=None, metavar="EXPR", help="judge against this, not the env's reward")
    propose_cmd.add_argument("--rollout-steps", type=int, default=12000, help="rollout steps sampled (default 12000)")
    propose_cmd.add_argument("--states", type=int, default=600, help="states the candidates are judged on (600)")
    add_states_from_flag(propose_cmd)
    propose_cmd.add_argument("--seed", type=int, default=0)
    propose_cmd.add_argument("--model", default=None, help="served model (default: the embedder's)")
    propose_cmd.add_argument("--out", type=Path, default=None, help="default: prompts/<env>__proposals__<stamp>")
    propose_cmd.add_argument("--every", action="store_true", help="also every candidate's config, configs/rank-NN")
    propose_cmd.add_argument(
        "--info-numbers",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="also candidates over the numbers the info carries that no quantity reads (default: on)",
    )
    add_embedder_flag(propose_cmd)
    refine_group = propose_cmd.add_argument_group("refinement: candidates judged by short training (Optuna)")
    refine_group.add_argument(
        "--refine", type=int, default=0, metavar="ROUNDS", help="rounds of training the leading candidates (0: none)"
    )
    refine_group.add_argument(
        "--budget", type=int, default=None, metavar="STEPS", help="first rung's steps (a 32nd of RL-Zoo's, >= 8192)"
    )
    refine_group.add_argument("--rungs", type=int, default=3, help="budget, 2x, 4x, ... (3)")
    refine_group.add_argument("--keep", type=int, default=8, help="candidates trained per round (8)")
    refine_group.add_argument("--parallel", type=int, default=1, metavar="N", help="trial processes here (1)")
    refine_group.add_argument("--episodes", type=int, default=10, help="held seeds per fitness (10)")
    refine_group.add_argument(
        "--seeds", type=int, default=1, help="training seeds per trial, from --seed: fitness is their mean (1)"
    )
    refine_group.add_argument(
        "--storage", default=None, metavar="URL", help="Optuna storage (default: OUT/trials.journal; an RDB URL)"
    )
    refine_group.add_argument(
        "--halving",
        choices=("async", "sync"),
        default="async",
        help="async: a trial goes on once in the better half so far (Optuna's pruner); sync: once its whole rung is"
        " scored, whatever the order of the queue (async)",
    )
    propose_cmd.set_defaults(handler=propose)
    return prompts_cmd
