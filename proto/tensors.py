"""numpy arrays <-> the `Tensor` message (raw little-endian C-order bytes, shape, dtype name)."""

from __future__ import annotations

import numpy as np
from linguafluid.proto import linguafluid_pb2 as pb

ALLOWED_DTYPES = frozenset({"float32", "float64", "int64", "int32", "bool", "uint8"})
# dtype -> name by dict lookup: `dtype.name` costs several microseconds, and every step sends a few tensors
_NAMES = {np.dtype(name).newbyteorder(order): name for name in ALLOWED_DTYPES for order in "<>="}


def to_tensor(array: np.ndarray) -> pb.Tensor:
    array = np.asarray(array)
    name = _NAMES.get(array.dtype)
    if name is None:
        raise TypeError(f"dtype {array.dtype} cannot travel as a Tensor ({sorted(ALLOWED_DTYPES)})")
    if array.dtype.byteorder == ">":
        array = array.astype(array.dtype.newbyteorder("<"))
    return pb.Tensor(data=array.tobytes(order="C"), shape=array.shape, dtype=name)


def from_tensor(tensor: pb.Tensor) -> np.ndarray:
    """Decode a Tensor, rejecting one whose bytes do not match its shape and dtype (ValueError)."""
    if tensor.dtype not in ALLOWED_DTYPES:
        raise ValueError(f"unsupported tensor dtype {tensor.dtype!r}")
    dtype = np.dtype(tensor.dtype).newbyteorder("<")
    shape = tuple(int(d) for d in tensor.shape)
    if any(d < 0 for d in shape):
        raise ValueError(f"negative tensor dimension in {shape}")
    expected = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
    if len(tensor.data) != expected:
        raise ValueError(f"tensor {shape} {tensor.dtype} needs {expected} bytes, got {len(tensor.data)}")
    return np.frombuffer(tensor.data, dtype=dtype).reshape(shape).astype(dtype.newbyteorder("="))  # writable copy
