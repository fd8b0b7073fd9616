"""Pictures of a worker's env for the dashboard: the default frames a task's record names (the env's own `image()`,
or for a derived task its `render()`) and their PNG encoding. A task with a picture of its own draws it in its
module (the pendulum's), with numpy alone: a frame costs milliseconds, not a matplotlib figure."""

from __future__ import annotations

import io
import os
from typing import Any

import numpy as np


def field(env: Any) -> np.ndarray:
    """The env's own picture (`image()`: Burgers' space-time field, the cylinder's vorticity with both bodies)."""
    return env.unwrapped.image()


def png(image: np.ndarray) -> bytes:
    from PIL import Image  # here: the task records name these frames, and `import linguafluid` reads the records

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
