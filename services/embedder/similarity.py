"""Cosine rewards from unit vectors, bit-identical for a given pair wherever it sits in a batch."""

from __future__ import annotations

import numpy as np


def cosine_rewards(goal: np.ndarray, descriptions: np.ndarray) -> np.ndarray:
    """cos(goal, d_i) for unit vectors: float32 results that depend on each pair only.

    A BLAS matrix-vector product may sum a row differently depending on its position, so the same sentence could
    score differently in two requests. Here the float32 products are exact in float64 and each row is summed by
    numpy's per-row pairwise reduction, which does the same arithmetic for every row.
    """
    products = descriptions.astype(np.float64) * goal.astype(np.float64)
    return np.clip(products.sum(axis=1), -1.0, 1.0).astype(np.float32)
