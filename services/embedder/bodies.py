"""A spec route's body as the core takes it: states as one float64 array, infos as a template reads them and
actions as one float64 array, the client's own rewards and episode-ending flags as arrays; a 413/422 naming the row
for anything that cannot be."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from linguafluid.embedder.errors import ApiError
from linguafluid.embedder.settings import EmbedderSettings
from linguafluid.proto.rest import SpecRewardsRequest


class CheckedStates(NamedTuple):
    observations: np.ndarray  # (rows, obs size), float64
    infos: list[dict[str, float | np.ndarray]] | None
    actions: np.ndarray | None  # (rows, action size), float64


def checked_states(settings: EmbedderSettings, body: SpecRewardsRequest) -> CheckedStates:
    """A body's observations and actions as float64 arrays and its infos as a template reads them; 413/422 naming
    the row for too many states, ragged or non-finite ones, or infos and actions that do not pair with them."""
    rows = len(body.observations)
    if rows > settings.max_texts:
        raise ApiError(413, "payload_too_large", f"observations: {rows} states, limit {settings.max_texts}")
    for name, values in (("infos", body.infos), ("actions", body.actions)):
        if values is not None and len(values) != rows:
            raise ApiError(422, "invalid_request", f"{name}: {len(values)} {name} for {rows} observations")
    observations = _matrix(body.observations, "observations")
    actions = _matrix(body.actions, "actions") if body.actions is not None else None
    infos = [_numbers(info, i) for i, info in enumerate(body.infos)] if body.infos is not None else None
    return CheckedStates(observations, infos, actions)


def _matrix(rows: list[list[float | int]], name: str) -> np.ndarray:
    """Rows of numbers as one float64 array; a 422 for ragged rows, a number too large, or a NaN (naming the row)."""
    try:
        matrix = np.array(rows, dtype=np.float64)
    except OverflowError:
        raise ApiError(422, "invalid_request", f"{name}: a number is too large for a float") from None
    except ValueError:
        raise ApiError(422, "invalid_request", f"{name}: every row must have the same length") from None
    finite = np.isfinite(matrix).reshape(len(rows), -1).all(axis=1)
    if not finite.all():
        row = int(np.argmin(finite))
        raise ApiError(422, "invalid_request", f"{name}[{row}]: not finite (NaN or infinite): no reward")
    return matrix.reshape(len(rows), -1)


def checked_physical_rewards(rewards: list[float | int], rows: int) -> np.ndarray:
    """A body's own rewards, one finite number per observation; else a 422 saying which rule they break."""
    if len(rewards) != rows:
        raise ApiError(422, "invalid_request", f"physical_rewards: {len(rewards)} for {rows} observations")
    if not all(math.isfinite(r) for r in rewards):
        raise ApiError(422, "invalid_request", "physical_rewards: every reward must be finite")
    return np.asarray(rewards, dtype=np.float64)


def checked_terminal(terminal: list[bool] | None, rows: int) -> np.ndarray | None:
    """A body's episode-ending flags, one per observation, as an array (None where it sends none); else a 422."""
    if terminal is None:
        return None
    if len(terminal) != rows:
        raise ApiError(422, "invalid_request", f"terminal: {len(terminal)} flags for {rows} observations")
    return np.asarray(terminal, dtype=bool)


def _numbers(info: dict[str, float | int | list[float | int]], row: int) -> dict[str, float | np.ndarray]:
    """A step's info as a template reads it: lists become arrays (so `*` is arithmetic, never repetition)."""
    numbers: dict[str, float | np.ndarray] = {}
    for key, value in info.items():
        array = np.asarray(value, dtype=np.float64)
        if not np.isfinite(array).all():
            raise ApiError(422, "invalid_request", f"infos[{row}]: {key} is not finite (NaN or infinite): no reward")
        numbers[key] = array if isinstance(value, list) else float(value)
    return numbers
