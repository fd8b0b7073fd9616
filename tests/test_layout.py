"""The installed package is a folder that static tools follow: `linguafluid/` of links to the files of services/ and
proto/ (a strict editable install, `make link`), not an import hook that only Python runs. mypy (`make typecheck`),
pyright and editors resolve `linguafluid.*` through it."""

from __future__ import annotations

import sys
from pathlib import Path

import linguafluid
import linguafluid.proto

ROOT = Path(__file__).resolve().parents[1]


def test_the_package_is_a_folder_of_links_to_services_and_proto() -> None:
    package = Path(linguafluid.__file__).parent
    assert package.name == "linguafluid" and package.is_dir() and not package.is_symlink()
    assert Path(linguafluid.proto.__file__).resolve() == ROOT / "proto" / "__init__.py"
    missing = [
        str(source.relative_to(ROOT))
        for folder, linked in ((ROOT / "services", package), (ROOT / "proto", package / "proto"))
        for source in folder.rglob("*.py")
        if "__pycache__" not in source.parts and not (linked / source.relative_to(folder)).is_file()
    ]
    assert not missing, f"not in {package} (a module added since the install: run `make setup`): {missing}"


def test_no_import_hook_maps_the_package() -> None:
    """setuptools' default editable install adds a finder to sys.meta_path; static tools run none."""
    hooks = [type(finder).__module__ for finder in sys.meta_path if "linguafluid" in type(finder).__module__]
    assert not hooks, hooks
    assert not any("__editable___linguafluid" in name for name in sys.modules)


def test_every_package_folder_is_listed_for_the_wheel() -> None:
    """setuptools builds the wheel from the `packages` list: a package folder missing from it would ship without
    its modules (the editable install links only what the list names, so a missing one fails here first)."""
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    folders = {
        ".".join(["linguafluid", *init.parent.relative_to(ROOT / "services").parts])
        for init in (ROOT / "services").rglob("__init__.py")
    } | {"linguafluid.proto"}
    assert folders - listed == set(), f"add them to [tool.setuptools] packages in pyproject.toml: {folders - listed}"
