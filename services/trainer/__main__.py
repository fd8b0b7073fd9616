"""`python -m linguafluid.trainer {train,evaluate,compare}`."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from linguafluid.trainer.config import ConfigError
from linguafluid.trainer.reward import EmbedderUnavailableError, RewardRequestError


def _train(args: argparse.Namespace) -> None:
    from linguafluid.trainer.plots import plot_training_curves
    from linguafluid.trainer.train import TrainOptions, train

    run_dir = train(
        TrainOptions(
            config_path=args.config,
            reward=args.reward,
            timesteps=args.timesteps,
            seed=args.seed,
            n_envs=args.envs,
            local=args.local,
            connect=args.connect,
            min_workers=args.min_workers,
            runs_dir=args.runs,
            resume=args.resume,
            progress_bar=not args.no_progress,
            embedder_url=args.embedder,
        )
    )
    plot_training_curves(run_dir)
    print(run_dir)


def _evaluate(args: argparse.Namespace) -> None:
    from linguafluid.trainer.evaluate import evaluate, markdown_row

    result = evaluate(args.run, episodes=args.episodes, embedder_url=args.embedder)
    print("| task | reward | tau | rho | physical return | episodes | timesteps |")
    print("|---|---|---|---|---|---|---|")
    print(markdown_row(result))
    print(f"eval.json and plots in {args.run}")


def _compare(args: argparse.Namespace) -> None:
    from linguafluid.trainer.compare import load_evals, paper_table

    print(paper_table(load_evals(args.runs)))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m linguafluid.trainer")
    sub = parser.add_subparsers(dest="command", required=True)

    train_cmd = sub.add_parser("train", help="PPO on the semantic or physical reward")
    train_cmd.add_argument("--config", type=Path, help="configs/<task>.yaml (not needed with --resume)")
    train_cmd.add_argument("--reward", choices=("semantic", "physical"), default="semantic")
    train_cmd.add_argument("--timesteps", type=int, default=None, help="default: the config's")
    train_cmd.add_argument("--seed", type=int, default=0)
    train_cmd.add_argument("--envs", type=int, default=None, help="in-process envs with --local (default: config)")
    train_cmd.add_argument("--local", action="store_true", help="in-process envs instead of Zenoh workers")
    train_cmd.add_argument("--connect", action="append", default=[], metavar="ENDPOINT", help="Zenoh endpoint")
    train_cmd.add_argument("--min-workers", type=int, default=1, help="wait for this many workers")
    train_cmd.add_argument("--runs", type=Path, default=Path("runs"), help="folder of run folders")
    train_cmd.add_argument("--resume", type=Path, default=None, metavar="RUN", help="continue a run")
    train_cmd.add_argument("--embedder", default=None, help="embedder URL (default: the config's)")
    train_cmd.add_argument("--no-progress", action="store_true", help="no progress bar")
    train_cmd.set_defaults(handler=_train)

    evaluate_cmd = sub.add_parser("evaluate", help="seeded rollouts of a trained policy")
    evaluate_cmd.add_argument("run", type=Path)
    evaluate_cmd.add_argument("--episodes", type=int, default=None, help="default: the config's (100)")
    evaluate_cmd.add_argument("--embedder", default=None, help="embedder URL (default: the config's)")
    evaluate_cmd.set_defaults(handler=_evaluate)

    compare_cmd = sub.add_parser("compare", help="the paper's table from evaluated runs")
    compare_cmd.add_argument("runs", type=Path, nargs="+")
    compare_cmd.set_defaults(handler=_compare)

    args = parser.parse_args(argv)
    if args.command == "train" and args.config is None and args.resume is None:
        parser.error("train needs --config (or --resume RUN)")
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    logging.getLogger("httpx").setLevel(logging.WARNING)  # one line per reward request otherwise
    try:
        args.handler(args)
    except (ConfigError, EmbedderUnavailableError, RewardRequestError, FileNotFoundError, TimeoutError) as error:
        print(f"error: {error}", file=sys.stderr)
        raise SystemExit(1) from None


if __name__ == "__main__":
    main()
