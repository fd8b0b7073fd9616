"""Numbers as the trainer, the workers' watchers and the dashboard report them: strict-JSON numbers (a NaN or an
infinity as null) and step rates. One module all of them import, so the dashboard needs nothing of the trainer's
or the watcher's internals."""

from __future__ import annotations

import math
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any


def finite_or_null(value: Any) -> Any:
    """The value with every non-finite float, at any depth of dicts, lists and tuples, replaced by None (JSON has no
    NaN: a figure not there yet, or a constant-reward rollout's undefined rank correlation, goes out as null)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {key: finite_or_null(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [finite_or_null(item) for item in value]
    return value


@dataclass
class StepRate:
    """A worker's env-steps/s over its last `window` state updates (a restarted worker starts it again)."""

    window: int = 50
    _samples: deque[tuple[float, int]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._samples = deque(maxlen=self.window)

    def add(self, total_steps: int) -> None:
        if self._samples and total_steps < self._samples[-1][1]:
            self._samples.clear()
        self._samples.append((time.monotonic(), total_steps))

    def per_second(self) -> float:
        if len(self._samples) < 2:
            return 0.0
        (t0, s0), (t1, s1) = self._samples[0], self._samples[-1]
        return (s1 - s0) / (t1 - t0) if t1 > t0 else 0.0
