"""The actions a worker accepts: a check per action space, built once, that names what is wrong with a request.

Box actions are floats within the box; Discrete and MultiDiscrete actions are integers within their range, kept
exactly as sent (an int64 tensor travels bit for bit). The common case of a Box whose components share one bound
takes two reductions; anything else the full check.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from gymnasium import spaces

FEW_ACTIONS = 64  # up to this many numbers the bounds are compared in Python, beyond it by numpy


class BadActionError(ValueError):
    """The actions of a request do not fit the worker's action space."""


def action_checker(space: spaces.Space, num_envs: int) -> Callable[[np.ndarray], np.ndarray]:
    """A function from a request's decoded actions to what the vector env steps, or a BadActionError."""
    if isinstance(space, spaces.Box):
        return _box_checker(space, num_envs)
    if isinstance(space, spaces.Discrete | spaces.MultiDiscrete):
        return _integer_checker(space, num_envs)
    raise TypeError(f"no action check for a {type(space).__name__} space")


def _check_shape(actions: np.ndarray, expected: tuple[int, ...]) -> None:
    if actions.shape != expected:
        raise BadActionError(f"actions of shape {actions.shape}, expected {expected}")


def _box_checker(space: spaces.Box, num_envs: int) -> Callable[[np.ndarray], np.ndarray]:
    expected = (num_envs, *space.shape)
    uniform = space.low.size and (space.low == space.low.flat[0]).all() and (space.high == space.high.flat[0]).all()
    # one low and one high for every component (the tasks here): the fast path; else nothing passes it
    low0, high0 = (float(space.low.flat[0]), float(space.high.flat[0])) if uniform else (np.inf, -np.inf)

    def check(actions: np.ndarray) -> np.ndarray:
        # NaN fails the comparisons and takes the full check below, which names what is wrong. A few actions (a
        # worker's usual request) are compared as Python floats: two numpy reductions cost more than the rest of
        # the check on a CPU that waited for the request
        if actions.shape == expected and actions.dtype.kind == "f":
            if actions.size <= FEW_ACTIONS:
                inside = all(low0 <= value <= high0 for value in actions.ravel().tolist())
            else:
                inside = actions.min() >= low0 and actions.max() <= high0
            if inside:
                return actions.astype(space.dtype, copy=False)
        _check_shape(actions, expected)
        if actions.dtype.kind != "f":
            raise BadActionError(f"actions must be floating point, not {actions.dtype}")
        if not np.all(np.isfinite(actions)):
            raise BadActionError("actions contain NaN or infinity")
        outside = (actions < space.low) | (actions > space.high)
        if outside.any():
            env = int(np.argwhere(outside)[0][0])
            raise BadActionError(
                f"action of env {env} outside [{space.low.min():g}, {space.high.max():g}]: {actions[env].tolist()}"
            )
        return actions.astype(space.dtype)

    return check


def _integer_checker(
    space: spaces.Discrete | spaces.MultiDiscrete, num_envs: int
) -> Callable[[np.ndarray], np.ndarray]:
    low: np.ndarray | np.int64
    high: np.ndarray | np.int64
    shape: tuple[int, ...]
    if isinstance(space, spaces.Discrete):
        low, high, shape = np.int64(space.start), np.int64(space.start + space.n - 1), ()
    else:
        low, high, shape = space.start.astype(np.int64), (space.start + space.nvec - 1).astype(np.int64), space.shape
    expected = (num_envs, *shape)

    def check(actions: np.ndarray) -> np.ndarray:
        _check_shape(actions, expected)
        if actions.dtype.kind not in "iu":
            raise BadActionError(f"actions of a {type(space).__name__} space must be integers, not {actions.dtype}")
        outside = (actions < low) | (actions > high)
        if outside.any():
            env = int(np.argwhere(outside)[0][0])
            raise BadActionError(f"action of env {env} outside {space}: {np.asarray(actions[env]).tolist()}")
        return actions.astype(np.int64, copy=False)

    return check
