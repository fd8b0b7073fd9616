"""`TrainOptions`: how one training run goes, and the command-line flags of `train` and `run`, made from it.

Each field that a command line may set carries its flag in its metadata (`flag(...)`: the name, the help, and any
other `argparse` keyword); `add_flags` adds one flag per such field and `from_arguments` reads them back, so a new
option is one field in one place. The config itself (`--config`, or `--env-id` with `--spec`) is the command's.
"""

from __future__ import annotations

import argparse
from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path
from typing import Any

from linguafluid.settings import TrainerSettings
from linguafluid.trainer.config import TaskConfig


def flag(name: str, help: str, **argparse_options: Any) -> dict[str, Any]:
    """A field's command-line flag, for its metadata: `field(default=..., metadata=flag("--seed", "..."))`."""
    return {"flag": name, "help": help, "argparse": argparse_options}


@dataclass
class TrainOptions:
    config_path: Path | None = field(
        default=None, metadata=flag("--config", "configs/<task>.yaml, or a config `prompts propose` wrote", type=Path)
    )
    reward: str = field(default="semantic", metadata=flag("--reward", "", choices=("semantic", "physical")))
    timesteps: int | None = field(default=None, metadata=flag("--timesteps", "default: the config's", type=int))
    seed: int = field(default=0, metadata=flag("--seed", "", type=int))
    n_envs: int | None = field(
        default=None, metadata=flag("--envs", "in-process envs with --local (default: config)", type=int)
    )
    local: bool = field(
        default=False, metadata=flag("--local", "in-process envs instead of Zenoh workers", action="store_true")
    )
    connect: list[str] | None = field(
        default=None, metadata=flag("--connect", "Zenoh endpoint", action="append", metavar="ENDPOINT")
    )
    min_workers: int = field(default=1, metadata=flag("--min-workers", "wait for this many workers", type=int))
    runs_dir: Path = field(
        default_factory=lambda: TrainerSettings().runs_dir,
        metadata=flag("--runs", "folder of run folders (default: $LF_RUNS_DIR or runs)", type=Path),
    )
    resume: Path | None = field(
        default=None, metadata=flag("--resume", "continue a run", type=Path, metavar="RUN", only="train")
    )
    checkpoint_every: int = field(
        default=50_000,
        metadata=flag("--checkpoint-every", "checkpoint period (default 50000)", type=int, metavar="STEPS"),
    )
    progress_bar: bool = field(default=True, metadata=flag("--no-progress", "no progress bar", action="store_false"))
    embedder_url: str | None = field(
        default=None,
        metadata=flag("--embedder", "embedder URL, or several with commas (default: $LF_EMBEDDER_URL or config)"),
    )
    overlap_steps: bool = field(
        default=True,
        metadata=flag(
            "--overlap",
            "send each step before the last one's bookkeeping; the same rollouts bit for bit (default: on)",
            action=argparse.BooleanOptionalAction,
        ),
    )
    threads: int | None = field(
        default=None,
        metadata=flag(
            "--threads",
            "torch's threads (default: torch's, every core); 1 for each of several runs sharing the cores",
            type=int,
            metavar="N",
        ),
    )
    config: TaskConfig | None = None  # the config itself, where it is not a file (train --env-id ID --spec SPEC)


def add_embedder_flag(parser: argparse.ArgumentParser) -> None:
    """`--embedder URL` into `embedder_url`, as `train` and `run` take it (TrainOptions' field): every command that
    talks to the embedder reads the same flag into the same field."""
    option = next(f for f in fields(TrainOptions) if f.name == "embedder_url")
    parser.add_argument(option.metadata["flag"], dest=option.name, default=None, help=option.metadata["help"])


def add_flags(parser: argparse.ArgumentParser, command: str) -> None:
    """One flag per TrainOptions field that has one (and that `command` takes), its default the field's."""
    for option in fields(TrainOptions):
        if "flag" not in option.metadata:
            continue
        settings = dict(option.metadata["argparse"])
        if settings.pop("only", command) != command:
            continue
        default = None if option.default is MISSING else option.default  # a factory's: resolved in from_arguments
        parser.add_argument(
            option.metadata["flag"], dest=option.name, default=default, help=option.metadata["help"] or None, **settings
        )


def from_arguments(args: argparse.Namespace, **given: Any) -> TrainOptions:
    """The options the parsed flags say, with `given` (e.g. the config) on top; a flag left unset keeps the field's
    default."""
    values = {
        option.name: getattr(args, option.name)
        for option in fields(TrainOptions)
        if "flag" in option.metadata and getattr(args, option.name, None) is not None
    }
    return TrainOptions(**{**values, **given})
