"""The `LF_*` settings that more than one service reads, as typed pydantic-settings objects (the embedder's own
live in `linguafluid.embedder.settings`; the trainer's are its options' variables, `linguafluid.trainer.options`).
Each is read when it is needed, so a variable set after import counts; a bad value fails there with the variable's
name. The README's settings table lists them all."""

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


def comma_list(value: str | None) -> list[str]:
    """A comma-separated list (`tcp/a:7447,tcp/b:7447` -> both), each entry stripped, blank ones dropped."""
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
        return comma_list(self.connect)

    @property
    def listen_endpoints(self) -> list[str]:
        return comma_list(self.listen)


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
