"""`RolloutTrace`: one evaluation episode, step by step, as the trainer's evaluation records it and the plots, the
tasks' panels and the studies read it."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class RolloutTrace:
    """What the env gave back after each action of one episode, and what was made of it afterwards."""

    obs: list[np.ndarray] = field(default_factory=list)  # the observation after each step
    action: list[np.ndarray] = field(default_factory=list)  # in the env's own units
    physical: list[float] = field(default_factory=list)  # the env's reward of each step
    info: list[dict[str, Any]] = field(default_factory=list)
    terminated: bool = False  # the episode ended on its own (not by the time limit)
    final_frame: np.ndarray | None = None  # the picture of the last state, where one was asked for
    semantic: np.ndarray | None = None  # the config's semantic reward of each step, once scored
    descriptions: list[str] | None = None  # the sentence of each post-step state, once scored

    @property
    def steps(self) -> np.ndarray:
        """1, 2, ..., the episode's length: the x axis of every per-step plot."""
        return np.arange(1, len(self.physical) + 1)
