"""Configs as the tests train them: a shipped config with a network of 8 units and short rollouts, written into the
test's folder (the product's options have no test-only fields)."""

from __future__ import annotations

from pathlib import Path

import yaml


def tiny_config(source: Path, folder: Path, n_steps: int) -> Path:
    config = yaml.safe_load(source.read_text())
    config.setdefault("ppo", {}).update(net_arch=[8], n_steps=n_steps)
    path = folder / f"tiny-{n_steps}-{source.name}"
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    return path
