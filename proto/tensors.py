"""numpy arrays <-> the `Tensor` message (raw little-endian C-order bytes, shape, dtype name)."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from linguafluid.proto import linguafluid_pb2 as pb

ALLOWED_DTYPES = frozenset({"float32", "float64", "int64", "int32", "bool", "uint8"})
# dtype -> name by dict lookup: `dtype.name` costs several microseconds, and every step sends a few tensors
_ORDERS: tuple[Literal["<", ">", "="], ...] = ("<", ">", "=")
_NAMES = {np.dtype(name).newbyteorder(order): name for name in ALLOWED_DTYPES for order in _ORDERS}


def to_tensor(array: np.ndarray) -> pb.Tensor:
    tensor = pb.Tensor()
    write_tensor(tensor, array)
    return tensor


def write_tensor(field: pb.Tensor, array: np.ndarray) -> None:
    """Fill a message's (empty) Tensor field in place: no Tensor is built and then copied in (every step does it)."""
    array = np.asarray(array)
    name = _NAMES.get(array.dtype)
    if name is None:
        raise TypeError(f"dtype {array.dtype} cannot travel as a Tensor ({sorted(ALLOWED_DTYPES)})")
    if array.dtype.byteorder == ">":
        array = array.astype(array.dtype.newbyteorder("<"))
    field.data = array.tobytes(order="C")
    field.shape.extend(array.shape)
    field.dtype = name


# name -> (the wire's little-endian dtype, this machine's, whether they are one): looked up once per tensor
_DECODE = {
    name: (np.dtype(name).newbyteorder("<"), np.dtype(name), np.dtype(name).newbyteorder("<") == np.dtype(name))
    for name in ALLOWED_DTYPES
}


def from_tensor(tensor: pb.Tensor, *, writable: bool = True) -> np.ndarray:
    """Decode a Tensor into an array in this machine's byte order, rejecting one whose bytes do not match its shape
    and dtype (ValueError). The array is a view of the message's bytes where `writable` is false and the byte order
    is this machine's (no copy: a caller that copies it into a larger array anyway), else its own writable copy.
    A handful of calls: every step decodes a few tensors on each side."""
    decoded = _DECODE.get(tensor.dtype)
    if decoded is None:
        raise ValueError(f"unsupported tensor dtype {tensor.dtype!r}")
    wire, native, same = decoded
    shape = tuple(tensor.shape)
    if shape and min(shape) < 0:
        raise ValueError(f"negative tensor dimension in {shape}")
    data = tensor.data  # read once: each read of a bytes field makes a new bytes object
    expected = math.prod(shape) * wire.itemsize
    if len(data) != expected:
        raise ValueError(f"tensor {shape} {tensor.dtype} needs {expected} bytes, got {len(data)}")
    array = np.frombuffer(data, dtype=wire).reshape(shape)
    if not same:
        return array.astype(native)
    return array.copy() if writable else array
