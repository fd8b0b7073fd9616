"""The registry of reward specs: id -> spec, kept as one JSON file per spec so that specs survive a restart.

A spec is stored as registered (canonical, with the serving model filled in), written to a temporary file and
renamed into place, so a crash mid-write leaves either the whole spec or none. Its built template and transform are
kept beside it in memory: a request never recompiles a template.

Each spec counts against the client that registered it first (`<id>.owner` beside it holds that client's
digest): one client may hold at most `max_per_client`, so no one key fills the registry for everyone. Registering
a spec that is already there costs nothing.
"""

from __future__ import annotations

import contextlib
import logging
import os
import re
import threading
from dataclasses import dataclass
from pathlib import Path

from linguafluid.private_files import private_directory, write_private
from linguafluid.spec import RewardTransform, StateTemplate
from linguafluid.spec.weighted import SPEC_BODY, AnySpec, PartsTemplate, WeightedSpec

log = logging.getLogger("linguafluid.embedder")

SPEC_ID = re.compile(r"^rs-[0-9a-f]{24}$")


class RegistryFullError(RuntimeError):
    pass


class QuotaExceededError(RegistryFullError):
    """The client holds its limit of specs."""


@dataclass(frozen=True)
class RegisteredSpec:
    """A spec, built: a plain one's template and transform, or a weighted one's parts (each a plain spec, built)
    and their weights, in the canonical order its rewards are summed in."""

    id: str
    spec: AnySpec
    template: StateTemplate | PartsTemplate
    transform: RewardTransform | None = None
    parts: tuple[RegisteredSpec, ...] = ()
    weights: tuple[float, ...] = ()

    @classmethod
    def of(cls, spec: AnySpec) -> RegisteredSpec:
        if isinstance(spec, WeightedSpec):
            parts = tuple(cls.of(part.spec) for part in spec.parts)
            weights = tuple(part.weight for part in spec.parts)
            return cls(spec.id, spec, spec.build(), parts=parts, weights=weights)
        return cls(spec.id, spec, spec.template.build(), spec.transform.build())


class SpecRegistry:
    def __init__(self, directory: Path, max_specs: int, max_per_client: int | None = None) -> None:
        self.directory = directory
        self.max_specs = max_specs
        self.max_per_client = max_per_client
        self._specs: dict[str, RegisteredSpec] = {}
        self._owners: dict[str, str] = {}  # spec id -> the client that registered it first
        self._lock = threading.Lock()
        self._load()

    def _load(self) -> None:
        if not self.directory.is_dir():
            return
        for path in sorted(self.directory.glob("rs-*.json")):
            self._read(path)
        log.info("%d reward specs loaded from %s", len(self._specs), self.directory)

    def _read(self, path: Path) -> RegisteredSpec | None:
        """The spec stored at `path` (and its owner), kept; None for a file that is unreadable or not its id's."""
        try:
            entry = RegisteredSpec.of(SPEC_BODY.validate_json(path.read_bytes()))
        except (OSError, ValueError) as error:
            log.warning("skipping unreadable spec %s: %s", path, error)
            return None
        if entry.id != path.stem:
            log.warning("skipping spec %s: its content hashes to %s", path, entry.id)
            return None
        self._specs[entry.id] = entry
        self._read_owner(path.with_suffix(".owner"))
        return entry

    def _read_owner(self, path: Path) -> None:
        # none (a spec registered without a client), or one being written: counted when it is there
        with contextlib.suppress(OSError):
            self._owners[path.stem] = path.read_text().strip()

    def get(self, spec_id: str) -> RegisteredSpec | None:
        """A registered spec, from memory or, where another replica sharing the folder registered it, from disk."""
        if not SPEC_ID.match(spec_id):
            return None
        entry = self._specs.get(spec_id)
        if entry is None and (self.directory / f"{spec_id}.json").is_file():
            with self._lock:
                entry = self._specs.get(spec_id) or self._read(self.directory / f"{spec_id}.json")
        return entry

    def all(self) -> list[RegisteredSpec]:
        return list(self._specs.values())

    def owned_by(self, client: str) -> list[RegisteredSpec]:
        """The specs `client` registered first (what it is shown of the registry: not other clients' specs)."""
        return [entry for spec_id, entry in self._specs.items() if self._owners.get(spec_id) == client]

    def held_by(self, client: str) -> int:
        """The specs `client` registered first, counted from the owner files on disk: replicas that share the
        spec folder share each client's count."""
        if self.directory.is_dir():
            for path in self.directory.glob("rs-*.owner"):
                if path.stem not in self._owners:
                    self._read_owner(path)
        return sum(owner == client for owner in self._owners.values())

    def add(self, spec: AnySpec, client: str = "") -> tuple[RegisteredSpec, bool]:
        """(the registered spec, whether it is new), a new one counted against `client`. Raises RegistryFullError
        (QuotaExceededError for the client's own limit), or OSError if it cannot be stored."""
        entry = RegisteredSpec.of(spec)
        path = self.directory / f"{entry.id}.json"
        with self._lock:
            # known here, or stored by another replica sharing the folder: its first owner keeps it
            known = self._specs.get(entry.id) or (self._read(path) if path.is_file() else None)
            if known is not None:
                return known, False
            if len(self._specs) >= self.max_specs:
                raise RegistryFullError(f"the registry holds its limit of {self.max_specs} specs")
            if client and self.max_per_client is not None and self.held_by(client) >= self.max_per_client:
                raise QuotaExceededError(f"this client holds its limit of {self.max_per_client} specs")
            private_directory(self.directory)
            if client:  # the owner first: a spec file is never left without the count it belongs to
                _write_atomically(path.with_suffix(".owner"), client)
                self._owners[entry.id] = client
            _write_atomically(path, spec.model_dump_json(indent=2))
            self._specs[entry.id] = entry
        return entry, True


def _write_atomically(path: Path, text: str) -> None:
    """`text` in `path` whole or not at all, readable by this user only (a client's spec is not the host's)."""
    temporary = path.with_suffix(f"{path.suffix}.{os.getpid()}.tmp")
    write_private(temporary, text)
    temporary.replace(path)
