"""`python -m linguafluid.trainer {train,run,evaluate,compare,prompts}`."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from linguafluid.client import EmbedderUnavailableError, RewardRequestError
from linguafluid.spec.templates import TemplateError
from linguafluid.spec.transforms import TransformError
from linguafluid.trainer.config import ConfigError, EmbedderClientConfig
from linguafluid.trainer.options import add_embedder_flag, add_flags
from linguafluid.trainer.prompts.arguments import add_prompts_parser
from linguafluid.trainer.records import RecordError
from linguafluid.trainer.vecenvs.remote import WorkerError

if TYPE_CHECKING:
    from linguafluid.trainer.options import TrainOptions

# Failures of the setting, not of the code: one clear line and exit status 1. Anything else (a numpy or SB3 error)
# is a bug and keeps its traceback.
OPERATIONAL_ERRORS = (
    ConfigError,
    RecordError,
    TemplateError,
    TransformError,
    EmbedderUnavailableError,
    RewardRequestError,
    WorkerError,
    ConnectionError,
    TimeoutError,
    FileNotFoundError,
)


def train_options(args: argparse.Namespace) -> TrainOptions:
    """The TrainOptions a parsed `train` or `run` command line asks for."""
    from linguafluid.trainer.options import from_arguments

    return from_arguments(args, config=_config_from_spec(args) if getattr(args, "env_id", None) else None)


def _config_from_spec(args: argparse.Namespace) -> object:
    """`--env-id ID --spec SPEC`: a config made of the env and a spec (a YAML or JSON file of a spec or a config,
    whose `label` it keeps, or a registered spec's id, asked of the embedder); `--env-id ID` alone: the env with no
    semantic reward, for `--reward physical`."""
    from linguafluid.spec.weighted import load_spec
    from linguafluid.trainer.config import config_for_env
    from linguafluid.trainer.reward import client_from_config

    label = None
    if args.spec is None:
        spec = None
    elif args.spec.startswith("rs-") and not Path(args.spec).exists():
        with client_from_config(EmbedderClientConfig(), url=args.embedder_url) as client:
            spec = client.spec(args.spec)
    else:
        try:
            spec = load_spec(args.spec)
            label = _label_of(Path(args.spec))
        except (OSError, ValueError) as error:
            raise ConfigError(f"--spec {args.spec}: {error}") from None
    return config_for_env(args.env_id, spec, args.imports, label=label)


def _label_of(path: Path) -> str | None:
    """The `label` a config file (or a spec file) carries, if any."""
    import yaml

    raw = yaml.safe_load(path.read_text())
    label = raw.get("label") if isinstance(raw, dict) else None
    return label if isinstance(label, str) else None


def _train(args: argparse.Namespace) -> None:
    from linguafluid.trainer.plots import plot_training_curves
    from linguafluid.trainer.train import train

    run_dir = train(train_options(args))
    plot_training_curves(run_dir)
    print(run_dir)


def _evaluate(args: argparse.Namespace) -> None:
    from linguafluid.sim.tasks import parse_make_argument
    from linguafluid.trainer.evaluate import evaluate
    from linguafluid.trainer.tables import baselines_line, markdown_row

    try:
        overrides = dict(parse_make_argument(item) for item in args.env)
    except ValueError as error:
        raise SystemExit(str(error)) from None
    result = evaluate(args.run, episodes=args.episodes, embedder_url=args.embedder_url, env_overrides=overrides)
    print("| task | reward | tau | rho | physical return | episodes | timesteps |")
    print("|---|---|---|---|---|---|---|")
    print(markdown_row(result))
    print(baselines_line(result))
    print(f"eval.json and plots in {args.run}")


def _run(args: argparse.Namespace) -> None:
    """The main job: train, evaluate, plot, and print the table row beside the physical-reward runs in --baseline."""
    from linguafluid.trainer.compare import committed_baseline, run_kind
    from linguafluid.trainer.evaluate import evaluate
    from linguafluid.trainer.plots import plot_training_curves
    from linguafluid.trainer.tables import baselines_line, markdown_row
    from linguafluid.trainer.train import train

    options = train_options(args)
    run_dir = train(options)
    plot_training_curves(run_dir)
    result = evaluate(run_dir, episodes=args.episodes, embedder_url=options.embedder_url)
    print()
    print("| task | reward | tau | rho | physical return | episodes | timesteps |")
    print("|---|---|---|---|---|---|---|")
    print(markdown_row(result))
    print(baselines_line(result))
    folder = options.baseline_runs or run_dir.parent
    baseline = committed_baseline(result["task"], folder, kind=run_kind(run_dir / "config.yaml"))
    if baseline:
        print(f"\nfor comparison, {baseline}")
    print(f"\nrun folder: {run_dir}\nplots: {', '.join(str(p) for p in sorted((run_dir / 'plots').glob('*.png')))}")


def _compare(args: argparse.Namespace) -> None:
    from linguafluid.trainer.compare import load_evals, paper_table

    print(paper_table(load_evals(args.runs)))


def parse_arguments(argv: list[str] | None = None) -> argparse.Namespace:
    """The command line, parsed and checked (argparse's usage error and exit where it does not hold together);
    `args.handler(args)` runs it."""
    parser = argparse.ArgumentParser(prog="python -m linguafluid.trainer")
    sub = parser.add_subparsers(dest="command", required=True)

    def add_training_arguments(command: argparse.ArgumentParser, name: str) -> None:
        add_flags(command, name)  # TrainOptions' fields; then where the config comes from, if not --config
        command.add_argument(
            "--env-id", default=None, help="instead of --config: any Gymnasium id, with --spec or --reward physical"
        )
        command.add_argument(
            "--spec", default=None, help="with --env-id: a spec or config file, or a registered spec id (rs-...)"
        )
        command.add_argument(
            "--import", dest="imports", action="append", default=[], metavar="MODULE", help="with --env-id"
        )

    train_cmd = sub.add_parser("train", help="PPO on the semantic or physical reward")
    add_training_arguments(train_cmd, "train")
    train_cmd.set_defaults(handler=_train)

    run_cmd = sub.add_parser("run", help="the main job: train, evaluate, print the table row")
    add_training_arguments(run_cmd, "run")
    run_cmd.add_argument("--episodes", type=int, default=None, help="evaluation episodes (default: config's)")
    run_cmd.set_defaults(handler=_run)

    evaluate_cmd = sub.add_parser("evaluate", help="seeded rollouts of a trained policy")
    evaluate_cmd.add_argument("run", type=Path)
    evaluate_cmd.add_argument("--episodes", type=int, default=None, help="default: the config's (100)")
    add_embedder_flag(evaluate_cmd)
    evaluate_cmd.add_argument(
        "--env", action="append", default=[], metavar="KEY=VALUE", help="env make argument, e.g. xi0=6 (repeatable)"
    )
    evaluate_cmd.set_defaults(handler=_evaluate)

    prompts_cmd = add_prompts_parser(sub)

    compare_cmd = sub.add_parser("compare", help="the paper's table from evaluated runs")
    compare_cmd.add_argument("runs", type=Path, nargs="+")
    compare_cmd.set_defaults(handler=_compare)

    args = parser.parse_args(argv)
    if args.command == "prompts" and args.prompts_command is None and args.config is None:
        prompts_cmd.error("prompts needs --config (judge a config's reward), or `prompts propose` (write them)")
    if args.command in ("train", "run"):
        if args.spec is not None and args.env_id is None:
            parser.error("--spec goes with --env-id: the env, and the reward spec to train it on")
        if args.env_id is not None and args.spec is None and args.reward != "physical":
            parser.error("--env-id needs --spec SPEC (the semantic reward), or --reward physical (the env's own)")
        if args.config_path is not None and args.env_id is not None:
            parser.error("give --config FILE or --env-id ID --spec SPEC, not both")
        if args.config_path is None and args.env_id is None and getattr(args, "resume", None) is None:
            parser.error(
                f"{args.command} needs --config FILE or --env-id ID --spec SPEC"
                + (" (or --resume RUN)" if args.command == "train" else "")
            )
    return args


def main(argv: list[str] | None = None) -> None:
    args = parse_arguments(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    logging.getLogger("httpx").setLevel(logging.WARNING)  # one line per reward request otherwise
    try:
        args.handler(args)
    except OPERATIONAL_ERRORS as error:
        print(f"error: {error}", file=sys.stderr)
        raise SystemExit(1) from None


if __name__ == "__main__":
    main()
