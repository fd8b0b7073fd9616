"""A spec route's body as the core takes it: states as one float64 array and infos as a template reads them, the
client's own rewards and episode-ending flags as arrays; a 413/422 naming the row for anything that cannot be."""

from __future__ import annotations

import math

import numpy as np
from linguafluid.embedder.errors import ApiError
from linguafluid.embedder.settings import EmbedderSettings
from linguafluid.proto.rest import SpecRewardsRequest


def checked_states(
    settings: EmbedderSettings, body: SpecRewardsRequest
) -> tuple[np.ndarray, list[dict[str, float | np.ndarray]] | None]:
    """A body's observations as one float64 array and its infos as a template reads them; 413/422 naming the row
    for too many states, ragged or non-finite ones, or infos that do not pair with them."""
    rows = len(body.observations)
    if rows > settings.max_texts:
        raise ApiError(413, "payload_too_large", f"observations: {rows} states, limit {settings.max_texts}")
    if body.infos is not None and len(body.infos) != rows:
        raise ApiError(422, "invalid_request", f"infos: {len(body.infos)} infos for {rows} observations")
    try:
        observations = np.array(body.observations, dtype=np.float64)
    except OverflowError:
        raise ApiError(422, "invalid_request", "observations: a number is too large for a float") from None
    except ValueError:
        raise ApiError(422, "invalid_request", "observations: every row must have the same length") from None
    finite = np.isfinite(observations).all(axis=1)
    if not finite.all():
        row = int(np.argmin(finite))
        raise ApiError(422, "invalid_request", f"observations[{row}]: not finite (NaN or infinite): no reward")
    infos = [_numbers(info, i) for i, info in enumerate(body.infos)] if body.infos is not None else None
    return observations, infos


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
