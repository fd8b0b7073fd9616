"""The sim wire codec: env data <-> the messages of proto/linguafluid.proto (infos, spaces, error replies). The
worker encodes with it and the trainer decodes; a worker in another language writes the same messages."""

from __future__ import annotations

from collections.abc import Sequence
from numbers import Real
from typing import Any

import numpy as np
import zenoh
from gymnasium import spaces
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.proto.tensors import from_tensor, to_tensor


def info_to_proto(info: dict[str, Any]) -> pb.Info:
    """Numbers and bools travel as scalars, numpy arrays as tensors; anything else stays on the worker."""
    message = pb.Info()
    for key, value in info.items():
        if isinstance(value, bool | np.bool_ | Real | np.integer | np.floating):  # (a complex number stays)
            message.scalars[key] = float(value)
        elif isinstance(value, np.ndarray) and value.dtype.kind in "fiub":
            message.tensors[key].CopyFrom(to_tensor(value))
    return message


def add_infos(field: Any, infos: Sequence[dict[str, Any]]) -> None:
    """Append one Info per env to a reply's repeated `infos`. Most steps of most envs carry none: an empty one is
    added in place, about a quarter of the cost of building one and copying it in (every step of every env pays it)."""
    for info in infos:
        if info:
            field.append(info_to_proto(info))
        else:
            field.add()


def info_from_proto(message: pb.Info) -> dict[str, Any]:
    if not message.ListFields():  # most steps of most envs carry none: 1 us, against 5 us to read two empty maps
        return {}
    info: dict[str, Any] = dict(message.scalars)
    info.update({key: from_tensor(tensor) for key, tensor in message.tensors.items()})
    return info


def box_to_proto(space: spaces.Space) -> pb.Box:
    if not isinstance(space, spaces.Box):
        raise TypeError(f"only Box observation spaces travel over the wire, not {type(space).__name__}")
    return pb.Box(low=to_tensor(space.low), high=to_tensor(space.high))


def box_from_proto(message: pb.Box) -> spaces.Box:
    low, high = from_tensor(message.low), from_tensor(message.high)
    return spaces.Box(low=low, high=high, dtype=low.dtype)


ACTION_SPACES = (spaces.Box, spaces.Discrete, spaces.MultiDiscrete)  # what a worker can serve


def set_action_space(spec: pb.EnvSpec, space: spaces.Space) -> None:
    """Write an action space into an EnvSpec: a Box, Discrete or MultiDiscrete, each in its own field."""
    if isinstance(space, spaces.Discrete):
        spec.discrete_action_space.CopyFrom(pb.Discrete(n=int(space.n), start=int(space.start)))
    elif isinstance(space, spaces.MultiDiscrete):
        spec.multi_discrete_action_space.CopyFrom(
            pb.MultiDiscrete(nvec=to_tensor(space.nvec.astype(np.int64)), start=to_tensor(space.start.astype(np.int64)))
        )
    elif isinstance(space, spaces.Box):
        spec.action_space.CopyFrom(box_to_proto(space))
    else:
        names = ", ".join(kind.__name__ for kind in ACTION_SPACES)
        raise TypeError(f"a {type(space).__name__} action space cannot be served (only {names})")


def action_space_of(spec: pb.EnvSpec) -> spaces.Space:
    """The action space an EnvSpec describes (`set_action_space`'s inverse)."""
    if spec.HasField("discrete_action_space"):
        return spaces.Discrete(spec.discrete_action_space.n, start=spec.discrete_action_space.start)
    if spec.HasField("multi_discrete_action_space"):
        message = spec.multi_discrete_action_space
        return spaces.MultiDiscrete(from_tensor(message.nvec), start=from_tensor(message.start))
    return box_from_proto(spec.action_space)


# Error replies of workers carry this encoding; an error without it comes from Zenoh itself (a query timeout).
ERROR_ENCODING = zenoh.Encoding.APPLICATION_PROTOBUF


class BadRequestError(ValueError):
    """A request a worker refuses: its ErrorReply's code and message."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code = code


def error_bytes(code: str, message: str) -> bytes:
    return pb.ErrorReply(code=code, message=message).SerializeToString()


def error_from_bytes(payload: bytes) -> pb.ErrorReply:
    reply = pb.ErrorReply()
    try:
        reply.ParseFromString(payload)
    except Exception:  # a peer that answered with plain text
        return pb.ErrorReply(code="unknown", message=payload.decode(errors="replace"))
    return reply
