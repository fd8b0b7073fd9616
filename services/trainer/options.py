"""`TrainOptions`: the trainer's one settings shape, how one run goes, and the command-line flags made from it.

Each field that a command line may set carries its flag in its metadata (`flag(...)`: the name, the help, the
environment variable it falls back to, and any other `argparse` keyword); `add_flags` adds one flag per such field
and `from_arguments` reads them back, a flag over its variable over the field's default (as TEI's launcher takes
each option as `--flag` or its variable). A field with a variable and no flag is read from the environment alone:
the stack's workers (`LF_WORKERS`) and the embedder's API key (`LF_EMBEDDER_API_KEY`, or the file
`LF_EMBEDDER_API_KEY_FILE` names: a secret never travels on a command line). So a new option is one field in one
place. The config itself (`--config`, or `--env-id` with `--spec`) is the command's: what to train, not how.
"""

from __future__ import annotations

import argparse
import os
from dataclasses import MISSING, Field, dataclass, field, fields
from pathlib import Path
from typing import Any

from linguafluid.settings import comma_list, read_secret
from linguafluid.trainer.config import TaskConfig


def flag(name: str, help: str, *, env: str | None = None, **argparse_options: Any) -> dict[str, Any]:
    """A field's command-line flag, for its metadata: `field(default=..., metadata=flag("--seed", "..."))`; `env`:
    the variable an unset flag falls back to."""
    return {"flag": name, "help": help, "env": env, "argparse": argparse_options}


def from_environment_only(variable: str, *, secret: bool = False) -> dict[str, Any]:
    """A field's metadata where no flag sets it, only `variable` (a secret: also from the file $VARIABLE_FILE)."""
    return {"env": variable, "secret": secret}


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
        default=Path("runs"),
        metadata=flag("--runs", "folder of run folders (default: $LF_RUNS_DIR or runs)", type=Path, env="LF_RUNS_DIR"),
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
        metadata=flag(
            "--embedder",
            "embedder URL, or several with commas (default: $LF_EMBEDDER_URL or config)",
            env="LF_EMBEDDER_URL",
        ),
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
    baseline_runs: Path | None = field(
        default=None,
        metadata=flag(
            "--baseline",
            "physical-reward runs to print beside the new one (default: $LF_BASELINE_RUNS, else the runs folder)",
            env="LF_BASELINE_RUNS",
            type=Path,
            metavar="DIR",
            only="run",
        ),
    )
    # the workers a stack started (TASK/NAME,...: `linguafluid up` and docker-compose.yml set it), which a trainer of
    # one of those tasks uses exactly, where its config pins none (env.workers)
    workers: str = field(default="", metadata=from_environment_only("LF_WORKERS"))
    embedder_api_key: str | None = field(
        default=None, metadata=from_environment_only("LF_EMBEDDER_API_KEY", secret=True)
    )
    config: TaskConfig | None = None  # the config itself, where it is not a file (train --env-id ID --spec SPEC)

    def workers_of(self, task: str) -> list[str]:
        """The workers of `task` in LF_WORKERS (none: discover them)."""
        pairs = (item.rpartition("/") for item in comma_list(self.workers))
        return [name for of_task, _, name in pairs if of_task == task]

    @classmethod
    def from_environment(cls, **given: Any) -> TrainOptions:
        """The options with no command line: each field from its variable where set, else its default; `given` on
        top (what `evaluate` and the prompt lab read: the embedder's URL and key)."""
        return from_arguments(argparse.Namespace(), **given)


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
        # a field with a variable (or a factory) resolves its default in from_arguments
        default = None if option.default is MISSING or option.metadata.get("env") else option.default
        parser.add_argument(
            option.metadata["flag"], dest=option.name, default=default, help=option.metadata["help"] or None, **settings
        )


def from_arguments(args: argparse.Namespace, **given: Any) -> TrainOptions:
    """The options the parsed flags say, with `given` (e.g. the config) on top; a flag left unset falls back to its
    variable, then to the field's default."""
    values = {}
    for option in fields(TrainOptions):
        value = getattr(args, option.name, None) if "flag" in option.metadata else None
        if value is None and option.metadata.get("env"):
            value = _from_variable(option)
        if value is not None:
            values[option.name] = value
    return TrainOptions(**{**values, **given})


def _from_variable(option: Field[Any]) -> Any:
    variable = option.metadata["env"]
    if option.metadata.get("secret"):
        return read_secret(variable)
    text = os.environ.get(variable)
    if not text:
        return None
    convert = option.metadata.get("argparse", {}).get("type", str)
    return convert(text)
