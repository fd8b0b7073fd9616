"""The `linguafluid` command: one entry point for every service and tool.

    linguafluid up [SERVICE...] [--task T | --config F] [--scale S=N] [--profile P] [--exit-code-from S]
                                                    docker-compose.yml as processes (--task: train T, with its
                                                    worker's profile; --config: train any config, a Gymnasium
                                                    id's on the generic worker)
    linguafluid embedder [--port 8100 ...]          the reward service        (python -m linguafluid.embedder)
    linguafluid sim --task pendulum --envs 8 ...    a simulation worker       (python -m linguafluid.sim)
    linguafluid router --listen tcp/0.0.0.0:7447    a Zenoh router            (python -m linguafluid.bus.router)
    linguafluid credentials                         Zenoh passwords, roles, embedder and dashboard keys, once
    linguafluid watch                               live per-worker summary   (python -m linguafluid.sim.watch)
    linguafluid dashboard --connect E --port 8200   the live dashboard        (python -m linguafluid.dashboard)
    linguafluid train | evaluate | compare | prompts | run    the trainer     (python -m linguafluid.trainer ...)

Each command hands the rest of the line to that module's own `main(argv)`, so `linguafluid sim --help` and
`python -m linguafluid.sim --help` say the same.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Callable
from pathlib import Path

TRAINER_COMMANDS = ("train", "run", "evaluate", "compare", "prompts")
COMMANDS: dict[str, tuple[str, str]] = {  # command -> (module whose main(argv) runs it, one line of help)
    "up": ("linguafluid.cli", "run docker-compose.yml's services natively as processes"),
    "embedder": ("linguafluid.embedder.__main__", "serve semantic rewards over HTTP"),
    "sim": ("linguafluid.sim.__main__", "serve a batch of envs over Zenoh"),
    "router": ("linguafluid.bus.router", "a Zenoh router for workers and trainers on several hosts"),
    "credentials": ("linguafluid.bus.credentials", "the stack's Zenoh passwords and keys (LF_CREDENTIALS_DIR)"),
    "watch": ("linguafluid.sim.watch", "a live summary of every worker's state stream"),
    "dashboard": ("linguafluid.dashboard.__main__", "the live dashboard in a browser (port 8200)"),
    **{command: ("linguafluid.trainer.__main__", f"trainer: {command}") for command in TRAINER_COMMANDS},
}


def _scale(text: str) -> tuple[str, int]:
    name, _, count = text.partition("=")
    if not name or not count.isdigit() or int(count) < 1:
        raise argparse.ArgumentTypeError(f"--scale takes SERVICE=N with N >= 1, not {text!r}")
    return name, int(count)


def up(argv: list[str]) -> None:
    from linguafluid.compose import worker_of
    from linguafluid.stack import Stack, StackError

    parser = argparse.ArgumentParser(prog="linguafluid up", description=COMMANDS["up"][1])
    parser.add_argument("services", nargs="*", help="services to start (with their dependencies); default: all")
    parser.add_argument("-f", "--file", type=Path, default=Path("docker-compose.yml"))
    parser.add_argument("--scale", type=_scale, action="append", default=[], metavar="SERVICE=N")
    parser.add_argument("--profile", action="append", default=[], help="also start services of this profile")
    parser.add_argument(
        "--task",
        default=None,
        help="the task to train (sets LF_TASK, adds its worker's profile); default: the compose file's LF_TASK default",
    )
    parser.add_argument(
        "--config",
        type=Path,
        default=None,
        help="train this config instead (any env id: its worker is the generic sim-gym); sets LF_CONFIG_DIR, LF_TASK",
    )
    parser.add_argument("--exit-code-from", default=None, metavar="SERVICE", help="stop all when it exits; its code")
    parser.add_argument("--abort-on-container-exit", action="store_true", help="stop all when any service exits")
    args = parser.parse_args(argv)
    if args.task is not None and args.config is not None:
        parser.error("give --task or --config, not both")
    worker_task: str | None = None  # the task whose worker's profile is added (None: the generic worker's)
    if args.task is not None:
        from linguafluid.sim.tasks import TASKS

        if args.task not in TASKS:
            parser.error(f"unknown task {args.task!r}; known: {', '.join(TASKS)}; for any other env: --config FILE")
        os.environ["LF_TASK"] = args.task  # docker-compose.yml's trainer reads configs/${LF_TASK}.yaml
        worker_task = args.task
    if args.config is not None:
        worker_task = _point_at_config(parser, args.config)
    from linguafluid.bus.credentials import default_directory, ensure_credentials

    # docker-compose.yml mounts the Zenoh passwords and the keys from here: made on first use, kept after
    credentials = ensure_credentials(default_directory())
    os.environ["LF_CREDENTIALS_DIR"] = str(credentials)
    print(f"linguafluid up: the dashboard's key is in {credentials / 'dashboard.key'} (open /?key=<it> once)")
    try:
        stack = Stack(args.file, scale=dict(args.scale), profiles=args.profile)
        if args.task is not None or args.config is not None:  # the compose file's worker of the task, its profile
            stack.profiles += worker_of(stack.services, worker_task).profiles
        code = stack.up(args.services, exit_code_from=args.exit_code_from, abort_on_exit=args.abort_on_container_exit)
    except (StackError, FileNotFoundError) as error:
        print(f"linguafluid up: error: {error}", file=sys.stderr)
        raise SystemExit(1) from None
    raise SystemExit(code)


def _point_at_config(parser: argparse.ArgumentParser, path: Path) -> str | None:
    """Point docker-compose.yml's trainer at a config (${LF_CONFIG_DIR}/${LF_TASK}.yaml) and its env's worker at the
    config's env (LF_ENV_ID and LF_ENV_IMPORT, for the generic sim-gym); the task whose worker serves it (None: the
    generic worker's, for an env that is none of ours)."""
    from linguafluid.trainer.config import ConfigError, load_config

    try:
        config = load_config(path)
    except ConfigError as error:
        parser.error(str(error))
    os.environ["LF_CONFIG_DIR"] = str(path.resolve().parent)
    os.environ["LF_TASK"] = path.stem
    os.environ["LF_ENV_ID"] = config.env.id
    if len(config.env.imports) > 1:
        parser.error(
            f"env.imports names {len(config.env.imports)} modules; the stack's worker imports one (LF_ENV_IMPORT): "
            "name the one that registers the env, or run natively (linguafluid sim --import MODULE ..., then train)"
        )
    os.environ["LF_ENV_IMPORT"] = config.env.imports[0] if config.env.imports else "linguafluid"
    return None if config.sim_task.derived else config.sim_task.name


def _usage() -> str:
    width = max(map(len, COMMANDS))
    lines = [f"  {name:{width}s}  {help_}" for name, (_, help_) in COMMANDS.items()]
    return "usage: linguafluid COMMAND [ARGS...]   (linguafluid COMMAND --help for its options)\n\n" + "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(_usage())
        raise SystemExit(0 if argv else 2)
    command, rest = argv[0], argv[1:]
    if command not in COMMANDS:
        print(f"linguafluid: unknown command {command!r}\n\n{_usage()}", file=sys.stderr)
        raise SystemExit(2)
    if command == "up":
        up(rest)
        return
    entry: Callable[[list[str]], object] = importlib.import_module(COMMANDS[command][0]).main
    result = entry([command, *rest] if command in TRAINER_COMMANDS else rest)
    if isinstance(result, int):
        raise SystemExit(result)


if __name__ == "__main__":
    main()
