"""Files only their owner reads, whatever the umask: secrets, and what the embedder stores of its clients (their
specs, the embedding store)."""

from __future__ import annotations

import os
from pathlib import Path


def private_directory(directory: Path) -> Path:
    """`directory`, made 0700 if it is new (one that exists keeps the mode its owner gave it)."""
    if not directory.exists():
        directory.mkdir(parents=True, mode=0o700, exist_ok=True)
        directory.chmod(0o700)  # mkdir's mode goes through the umask; chmod's does not
    return directory


def create_private(path: Path) -> None:
    """`path` as an empty 0600 file if it is not there (so that what opens it next, sqlite, keeps that mode)."""
    os.close(os.open(path, os.O_WRONLY | os.O_CREAT, 0o600))


def write_private(path: Path, text: str) -> None:
    """`text` in `path`, 0600 from the moment the file exists."""
    descriptor = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(descriptor, "w") as file:
        file.write(text)
    path.chmod(0o600)  # a file that was there before keeps its mode through os.open
