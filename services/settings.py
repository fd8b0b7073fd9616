"""The `LF_*` settings that more than one service reads, as typed pydantic-settings objects (the embedder's own
live in `linguafluid.embedder.settings`). Each is read when it is needed, so a variable set after import counts;
a bad value fails there with the variable's name. The README's settings table lists them all."""

from __future__ import annotations

import ipaddress
import os
from pathlib import Path
from typing import Literal

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict

CACHE_HOME = Path.home() / ".cache" / "linguafluid"


def read_secret(name: str) -> str | None:
    """$NAME, else the contents of the file named by $NAME_FILE (compose mounts its secrets as files under
    /run/secrets), stripped; None when neither is set. Secrets travel by environment or file, never on a command
    line, where `ps` shows them."""
    if os.environ.get(name):
        return os.environ[name]
    path = os.environ.get(f"{name}_FILE")
    if not path:
        return None
    try:
        return Path(path).read_text().strip() or None
    except OSError as error:
        raise ValueError(f"{name}_FILE={path}: cannot read the secret: {error.strerror}") from None


def is_loopback(host: str) -> bool:
    """Whether a host (an address, or "localhost") is this machine only: a host name may resolve to anything."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def split_endpoints(value: str | None) -> list[str]:
    """`tcp/a:7447,tcp/b:7447` -> both; blank entries dropped."""
    return [part.strip() for part in (value or "").split(",") if part.strip()]


class ZenohSettings(BaseSettings):
    """Where workers, trainers and watchers find each other (`LF_ZENOH_CONNECT`, `LF_ZENOH_LISTEN`, `LF_ZENOH_MODE`):
    comma-separated endpoints; the mode defaults by topology (client with one endpoint to connect to, else peer).
    `LF_ZENOH_CONFIG` names a Zenoh config file that every session starts from."""

    model_config = SettingsConfigDict(env_prefix="LF_ZENOH_", extra="ignore")

    connect: str = ""
    listen: str = ""
    mode: Literal["peer", "client", "router"] | None = None
    config: str = ""  # LF_ZENOH_CONFIG: a Zenoh config file read by every session (credentials, access control)

    @property
    def connect_endpoints(self) -> list[str]:
        return split_endpoints(self.connect)

    @property
    def listen_endpoints(self) -> list[str]:
        return split_endpoints(self.listen)


class LbmSettings(BaseSettings):
    """`LF_LBM_CACHE_DIR`: where the cylinder env keeps its computed warm-up flows."""

    model_config = SettingsConfigDict(env_prefix="LF_LBM_", extra="ignore")

    cache_dir: Path = Field(default=CACHE_HOME / "lbm")


class ModelStoreSettings(BaseSettings):
    """`LF_MODEL_DIR`: where provisioned sentence-transformers models live (default: the XDG cache)."""

    model_config = SettingsConfigDict(env_prefix="LF_", extra="ignore")

    model_dir: Path | None = None
    xdg_cache_home: Path | None = Field(default=None, validation_alias="XDG_CACHE_HOME")

    @property
    def resolved_model_dir(self) -> Path:
        if self.model_dir is not None:
            return self.model_dir
        return (self.xdg_cache_home or Path.home() / ".cache") / "linguafluid" / "models"


class TrainerSettings(BaseSettings):
    """The trainer's: how it reaches the embedder (`LF_EMBEDDER_URL`, over the config's; `LF_EMBEDDER_API_KEY` or
    the file `LF_EMBEDDER_API_KEY_FILE` names) and
    where run folders go (`LF_RUNS_DIR`, the default of `--runs`) and where `run` finds the physical-reward runs it
    prints beside a new one (`LF_BASELINE_RUNS`, the default of `run --baseline`; unset: the runs folder); the
    workers a stack started (`LF_WORKERS`: TASK/NAME,...; `linguafluid up` and docker-compose.yml set it), which a
    trainer of one of those tasks uses exactly, where its config pins none (env.workers)."""

    model_config = SettingsConfigDict(env_prefix="LF_", extra="ignore")

    embedder_url: str | None = None
    embedder_api_key: str | None = Field(default_factory=lambda: read_secret("LF_EMBEDDER_API_KEY"))
    runs_dir: Path = Path("runs")
    baseline_runs: Path | None = None
    workers: str = ""

    def workers_of(self, task: str) -> list[str]:
        """The workers of `task` in LF_WORKERS (none: discover them)."""
        pairs = (item.strip().rpartition("/") for item in self.workers.split(",") if item.strip())
        return [name for of_task, _, name in pairs if of_task == task]
