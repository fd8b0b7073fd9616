"""Fields to RGB images for `render_mode="rgb_array"`, without a figure (fast enough for videos)."""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps


def colormap_image(field: np.ndarray, low: float, high: float, cmap: str, min_size: int = 64) -> np.ndarray:
    """(H, W) values -> (H', W', 3) uint8, each value a block of pixels so small fields stay visible."""
    normalised = np.clip((field - low) / (high - low), 0.0, 1.0)
    rgb = (colormaps[cmap](normalised)[..., :3] * 255).astype(np.uint8)
    repeat = max(1, -(-min_size // max(field.shape[0], 1)))
    return np.repeat(rgb, repeat, axis=0)
