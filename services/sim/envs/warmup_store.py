"""The cylinder env's warm-up flows, computed once per configuration and kept on disk (`LF_LBM_CACHE_DIR`) and
in memory. A torn or foreign file is computed again; a file is written whole or not at all (`os.replace`), so
concurrent workers never read half of one."""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
from linguafluid.settings import LbmSettings
from linguafluid.sim.physics.lbm import SimulationState

CACHE_VERSION = 1  # bump when the scheme changes what a warm-up computes


def cache_dir() -> Path:
    return LbmSettings().cache_dir


def warmup_key(configuration: str) -> str:
    """A short name for one warm-up: a hash of everything that decides its flow."""
    return hashlib.sha256(f"v{CACHE_VERSION} {configuration}".encode()).hexdigest()[:16]


def warmup_path(key: str) -> Path:
    return cache_dir() / f"cylinder-wake-{key}.npz"


MEMORY: dict[str, SimulationState] = {}  # in-memory copies of the files, shared in a process


def warmup(
    key: str, compute: Callable[[], SimulationState], shape: tuple[int, ...], dtype: np.dtype
) -> SimulationState:
    """The warm-up named `key`: from memory, else from its file where that holds a state of this `shape` and
    `dtype`, else `compute()`d and written."""
    if key in MEMORY:
        return MEMORY[key]
    path = warmup_path(key)
    state = None
    if path.exists():
        try:
            with np.load(path) as data:
                state = SimulationState(g=data["g"], outlet=data["outlet"], time=int(data["time"]))
        except (OSError, ValueError, KeyError):
            state = None  # a torn or foreign file: compute it again
    if state is None or state.g.shape != shape or state.g.dtype != dtype:
        state = compute()
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_suffix(f".{os.getpid()}.tmp.npz")
        np.savez(partial, g=state.g, outlet=state.outlet, time=state.time)
        os.replace(partial, path)  # atomic: concurrent workers never read half a file
    MEMORY[key] = state
    return state
