"""Another revision of this repository's code, for a benchmark that runs it beside this tree's in one run (old
and new side by side, on the same machine at the same moment)."""

from __future__ import annotations

import subprocess
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


@contextmanager
def revision(rev: str) -> Iterator[str]:
    """A PYTHONPATH under which `linguafluid` is `rev`'s code: its tree, unpacked in a temporary folder and laid
    out as pyproject.toml's package-dir maps it (linguafluid = services/, linguafluid.proto = proto/)."""
    with tempfile.TemporaryDirectory(prefix="lf-revision-") as scratch:
        tree, shim = Path(scratch) / "tree", Path(scratch) / "shim"
        tree.mkdir()
        shim.mkdir()
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(tree)], input=archive, check=True)
        (tree / "services" / "proto").symlink_to(tree / "proto")
        (shim / "linguafluid").symlink_to(tree / "services")
        yield str(shim)
