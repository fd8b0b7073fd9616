"""Every transform scores a state's vector the same to the bit wherever it stands: alone, at any row of a batch of
any size, in memory of any alignment (numpy hands a BLAS product rows at different offsets, and a matrix-vector
product sums a row differently by where it lands)."""

from __future__ import annotations

import numpy as np
import pytest
from linguafluid.spec import TransformSpec

KINDS = [
    {"kind": "raw"},
    {"kind": "minmax", "best": "b", "worst": "w"},
    {"kind": "contrast", "baseline": "a"},
    {"kind": "projection", "baseline": "a", "alpha": 0.75},
    {"kind": "projection", "baseline": "a", "alpha": 0.5, "shift": -0.25},
]


def unit(rows: np.ndarray) -> np.ndarray:
    return (rows / np.linalg.norm(rows, axis=-1, keepdims=True)).astype(np.float32)


@pytest.mark.parametrize("spec", KINDS, ids=lambda spec: spec["kind"] + ("+shift" if "shift" in spec else ""))
def test_a_state_scores_the_same_to_the_bit_at_any_row_of_any_batch(spec: dict) -> None:
    rng = np.random.default_rng(7)
    transform = TransformSpec.model_validate(spec).build()
    goal, state = unit(rng.standard_normal(384)), unit(rng.standard_normal(384))
    anchors = unit(rng.standard_normal((len(transform.anchors), 384)))
    alone = transform.apply(goal, anchors, state[None, :])[0]
    for size in (2, 3, 5, 17, 64, 257):
        for offset in range(4):  # the batch's rows start 0 to 3 floats into their buffer
            buffer = np.empty(size * 384 + offset, dtype=np.float32)
            batch = buffer[offset:].reshape(size, 384)
            batch[:] = unit(rng.standard_normal((size, 384)))
            row = int(rng.integers(size))
            batch[row] = state
            assert transform.apply(goal, anchors, batch)[row] == alone, (size, offset, row)
