"""numpy arrays <-> the `Tensor` message (raw little-endian C-order bytes, shape, dtype name)."""

from __future__ import annotations

import math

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


# name -> (the wire's little-endian dtype, this machine's, whether they are one): looked up once per tensor
_DECODE = {
    name: (np.dtype(name).newbyteorder("<"), np.dtype(name), np.dtype(name).newbyteorder("<") == np.dtype(name))
    for name in ALLOWED_DTYPES
}


def from_tensor(tensor: pb.Tensor) -> np.ndarray:
    """Decode a Tensor into a writable array in this machine's byte order, rejecting one whose bytes do not match
    its shape and dtype (ValueError). A handful of calls: every step decodes a few tensors on each side."""
    decoded = _DECODE.get(tensor.dtype)
    if decoded is None:
        raise ValueError(f"unsupported tensor dtype {tensor.dtype!r}")
    wire, native, same = decoded
    shape = tuple(tensor.shape)
    if shape and min(shape) < 0:
        raise ValueError(f"negative tensor dimension in {shape}")
    expected = math.prod(shape) * wire.itemsize
    if len(tensor.data) != expected:
        raise ValueError(f"tensor {shape} {tensor.dtype} needs {expected} bytes, got {len(tensor.data)}")
    array = np.frombuffer(tensor.data, dtype=wire).reshape(shape)
    return array.copy() if same else array.astype(native)
