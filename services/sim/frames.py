"""Pictures of a worker's env for the dashboard: RGB arrays per task (the registry names each task's function)
and their PNG encoding. Drawn with numpy alone: a frame costs milliseconds, not a matplotlib figure."""

from __future__ import annotations

import io
import os
from typing import Any

import numpy as np
from PIL import Image

PENDULUM_SIZE = 160


def pendulum(env: Any) -> np.ndarray:
    """The pendulum as Gymnasium's Pendulum-v1 defines it (theta = 0 upright, counter-clockwise positive): a dark
    rod from the pivot, a red bob, and a grey ring where the bob can be."""
    theta = float(env.unwrapped.state[0])
    n = PENDULUM_SIZE
    y, x = np.mgrid[0:n, 0:n].astype(np.float64)
    centre, length = n / 2, 0.4 * n
    tip = np.array([centre - length * np.sin(theta), centre - length * np.cos(theta)])  # (x, y), y down
    image = np.full((n, n, 3), 255, dtype=np.uint8)
    ring = np.abs(np.hypot(x - centre, y - centre) - length) < 0.8
    image[ring] = (210, 210, 210)
    along = np.clip(((x - centre) * (tip[0] - centre) + (y - centre) * (tip[1] - centre)) / length**2, 0.0, 1.0)
    rod = np.hypot(x - centre - along * (tip[0] - centre), y - centre - along * (tip[1] - centre)) < 3.0
    image[rod] = (60, 60, 60)
    image[np.hypot(x - tip[0], y - tip[1]) < 9.0] = (200, 40, 40)
    image[np.hypot(x - centre, y - centre) < 3.5] = (0, 0, 0)
    return image


def field(env: Any) -> np.ndarray:
    """The env's own picture (`image()`: Burgers' space-time field, the cylinder's vorticity with both bodies)."""
    return env.unwrapped.image()


def png(image: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image, dtype=np.uint8)).save(buffer, format="PNG", compress_level=1)
    return buffer.getvalue()


def rendered(env: Any) -> np.ndarray:
    """What a Gymnasium env draws of itself (`render()`, made with render_mode="rgb_array"): a derived task's frame."""
    # classic control draws with pygame: off screen, no sound, and no greeting on stdout
    for variable, value in (
        ("PYGAME_HIDE_SUPPORT_PROMPT", "1"),
        ("SDL_VIDEODRIVER", "dummy"),
        ("SDL_AUDIODRIVER", "dummy"),
    ):
        os.environ.setdefault(variable, value)
    image = env.render()
    if isinstance(image, list | tuple):  # a vector env's render gives one picture per env
        image = image[0]
    if not isinstance(image, np.ndarray) or image.ndim != 3:
        raise ValueError(f"the env renders no RGB array (render_mode {getattr(env, 'render_mode', None)!r})")
    return image
