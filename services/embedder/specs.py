"""The registry of reward specs: id -> spec, kept as one JSON file per spec so that specs survive a restart.

A spec is stored as registered (canonical, with the serving model filled in), written to a temporary file and
renamed into place, so a crash mid-write leaves either the whole spec or none. Its built template and transform are
kept beside it in memory: a request never recompiles a template.
"""

from __future__ import annotations

import logging
import os
import re
import threading
from dataclasses import dataclass
from pathlib import Path

from linguafluid.spec import RewardSpec, RewardTransform, StateTemplate

log = logging.getLogger("linguafluid.embedder")

SPEC_ID = re.compile(r"^rs-[0-9a-f]{24}$")


class RegistryFullError(RuntimeError):
    pass


@dataclass(frozen=True)
class RegisteredSpec:
    id: str
    spec: RewardSpec
    template: StateTemplate
    transform: RewardTransform

    @classmethod
    def of(cls, spec: RewardSpec) -> RegisteredSpec:
        return cls(spec.id, spec, spec.template.build(), spec.transform.build())


class SpecRegistry:
    def __init__(self, directory: Path, max_specs: int) -> None:
        self.directory = directory
        self.max_specs = max_specs
        self._specs: dict[str, RegisteredSpec] = {}
        self._lock = threading.Lock()
        self._load()

    def _load(self) -> None:
        if not self.directory.is_dir():
            return
        for path in sorted(self.directory.glob("rs-*.json")):
            try:
                entry = RegisteredSpec.of(RewardSpec.model_validate_json(path.read_bytes()))
            except (OSError, ValueError) as error:
                log.warning("skipping unreadable spec %s: %s", path, error)
                continue
            if entry.id != path.stem:
                log.warning("skipping spec %s: its content hashes to %s", path, entry.id)
                continue
            self._specs[entry.id] = entry
        log.info("%d reward specs loaded from %s", len(self._specs), self.directory)

    def get(self, spec_id: str) -> RegisteredSpec | None:
        return self._specs.get(spec_id) if SPEC_ID.match(spec_id) else None

    def all(self) -> list[RegisteredSpec]:
        return list(self._specs.values())

    def add(self, spec: RewardSpec) -> tuple[RegisteredSpec, bool]:
        """(the registered spec, whether it is new). Raises RegistryFullError, or OSError if it cannot be stored."""
        entry = RegisteredSpec.of(spec)
        with self._lock:
            if entry.id in self._specs:
                return self._specs[entry.id], False
            if len(self._specs) >= self.max_specs:
                raise RegistryFullError(f"the registry holds its limit of {self.max_specs} specs")
            self.directory.mkdir(parents=True, exist_ok=True)
            path = self.directory / f"{entry.id}.json"
            temporary = path.with_suffix(f".{os.getpid()}.tmp")
            temporary.write_text(spec.model_dump_json(indent=2))
            temporary.replace(path)
            self._specs[entry.id] = entry
        return entry, True
