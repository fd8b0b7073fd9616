"""Typed settings of the embedder service, read from `LF_EMBEDDER_*` environment variables."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from linguafluid.embedder.models import served_name
from linguafluid.settings import is_loopback, read_secret
from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

Precision = Literal["auto", "fp32", "bf16"]


class EmbedderSettings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="LF_EMBEDDER_", extra="ignore")

    # Comma-separated model specs; the first is the default. Each is a known name, a local folder or a hub id,
    # optionally prefixed by the name to serve it under: "mini=/models/my-minilm".
    models: str = "all-mpnet-base-v2"
    model_dir: Path | None = Field(default=None, description="default: $LF_MODEL_DIR or ~/.cache/linguafluid/models")
    host: str = "127.0.0.1"  # loopback unless asked: docker-compose.yml sets 0.0.0.0 inside its network
    port: int = 8100
    device: str = "auto"  # "auto": cuda when available, else cpu
    precision: Precision = "auto"  # "auto": bf16 on CUDA or on CPUs with AMX / AVX512-BF16, else fp32
    compile: bool = False  # torch.compile the transformer: faster, but minutes of start-up per model on 2 cores
    threads: int | None = Field(default=None, ge=1, description="torch intra-op threads (default: torch's)")

    # when set, API endpoints require `Authorization: Bearer <key>`; LF_EMBEDDER_API_KEY, or the file that
    # LF_EMBEDDER_API_KEY_FILE names (compose's secrets)
    api_key: str | None = Field(default_factory=lambda: read_secret("LF_EMBEDDER_API_KEY"))
    # a key per client, one per line ('#' starts a comment): each is a client of its own for fairness and quotas
    api_keys_file: Path | None = None
    allow_open: bool = Field(default=False, description="serve a non-loopback address without an API key")

    max_texts: int = Field(default=1024, ge=1)
    max_chars: int = Field(default=2000, ge=1)
    max_body_bytes: int = Field(default=4 * 1024 * 1024, ge=1024)
    max_queue: int = Field(default=8192, ge=1, description="texts waiting for the encoder before 429")
    max_queue_per_client: int = Field(default=4096, ge=1, description="texts one client may have waiting, before 429")
    # new texts (those no cache holds) one client may send the encoder a second, on average (`budget.py`): a request
    # is admitted while the client's balance is not negative (it refills up to max(this, max_texts)); beyond, 429
    client_texts_per_s: float = Field(default=1000.0, gt=0)

    max_batch: int = Field(default=64, ge=1)
    # a forward pass costs about its texts times the longest one (padding): a batch stops at this many padded
    # characters, so that long texts make smaller batches and a short request waits behind a bounded pass
    max_batch_chars: int = Field(default=32_768, ge=1, description="texts x longest text per batch, in characters")
    max_wait_ms: float = Field(default=2.0, ge=0)

    cache_bytes: int = Field(default=512 * 1024 * 1024, ge=0)
    cache_dir: Path | None = None  # persistent embedding store (SQLite); off when unset
    disk_cache_bytes: int = Field(default=2 * 1024**3, ge=1024 * 1024, description="bound of the disk store")

    # Registered reward specs, one JSON file each: default <cache_dir>/specs, else ~/.cache/linguafluid/specs.
    spec_dir: Path | None = None
    max_specs: int = Field(default=10_000, ge=1, description="registered specs before 507")
    max_specs_per_client: int = Field(default=1_000, ge=1, description="specs one client (API key) may register")

    def spec_directory(self) -> Path:
        if self.spec_dir is not None:
            return self.spec_dir
        if self.cache_dir is not None:
            return self.cache_dir / "specs"
        return Path.home() / ".cache" / "linguafluid" / "specs"

    @property
    def open_to_the_network(self) -> bool:
        """Whether it would serve beyond this machine with no key: refused at start unless `allow_open`."""
        return not self.api_keys() and not is_loopback(self.host)

    def api_keys(self) -> list[str]:
        """Every key a request may carry: `api_key`, and each line of `api_keys_file`."""
        keys = [self.api_key] if self.api_key else []
        if self.api_keys_file is not None:
            try:
                lines = self.api_keys_file.read_text().splitlines()
            except OSError as error:
                raise ValueError(f"LF_EMBEDDER_API_KEYS_FILE={self.api_keys_file}: {error.strerror}") from None
            keys += [line.strip() for line in lines if line.strip() and not line.lstrip().startswith("#")]
        return keys

    @field_validator("api_keys_file")
    @classmethod
    def _readable_keys_file(cls, value: Path | None) -> Path | None:
        if value is not None and not value.is_file():
            raise ValueError(f"{value}: no such file (one API key per line)")
        return value

    @field_validator("models")
    @classmethod
    def _distinct_named_models(cls, value: str) -> str:
        names = [name for name, _ in _parse_model_specs(value)]
        if not names:
            raise ValueError("LF_EMBEDDER_MODELS must name at least one model")
        if len(set(names)) != len(names):
            raise ValueError(f"LF_EMBEDDER_MODELS serves two models under one name: {names}; use name=spec")
        return value

    def named_model_specs(self) -> list[tuple[str, str]]:
        """(served name, spec) per configured model, the default first."""
        return _parse_model_specs(self.models)


def _parse_model_specs(value: str) -> list[tuple[str, str]]:
    pairs = []
    for entry in (part.strip() for part in value.split(",")):
        if not entry:
            continue
        name, separator, spec = entry.partition("=")
        pairs.append((name.strip(), spec.strip()) if separator else (served_name(entry), entry))
    return pairs
