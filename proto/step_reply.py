"""A step's reply on the wire, in one place: the worker encodes it, RemoteVecEnv decodes it.

Two layouts (`StepReply` in proto/linguafluid.proto). Dense: a terminal-observation row and an info for every
env. Compact: only the rows of the envs whose episode ended and the infos of the envs that carry any, which on most
steps of most envs is none at all. A worker answers compact where the request asks (`StepRequest.compact_reply`);
an older worker ignores the flag and answers dense, which `decode` reads just as well.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.proto.messages import add_infos, info_from_proto, info_to_proto
from linguafluid.proto.tensors import from_tensor, write_tensor


@dataclass
class BatchStep:
    """One step of N envs, as a worker's batch gives it (`linguafluid.sim.batch.EnvBatch.step`) and `encode` writes
    it."""

    observations: np.ndarray
    rewards: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray
    terminal_observations: np.ndarray  # rows meaningful where an episode ended
    infos: list[dict[str, Any]]


class DecodedStep(NamedTuple):
    observations: np.ndarray  # writable: the caller's own
    rewards: np.ndarray
    terminated: Any  # a sequence of N bools
    truncated: Any
    terminal_observations: Any  # the rows of every env (dense), or {env: row} of the envs that ended (compact)
    infos: list[dict[str, Any]]


def encode(seq: int, result: BatchStep, *, compact: bool) -> bytes:
    """The serialized StepReply of one batch step, built in place in one message."""
    terminated, truncated = result.terminated.tolist(), result.truncated.tolist()
    reply = pb.StepReply(seq=seq, terminated=terminated, truncated=truncated, compact=compact)
    write_tensor(reply.observations, result.observations)
    write_tensor(reply.rewards, result.rewards)
    if not compact:
        write_tensor(reply.terminal_observations, result.terminal_observations)
        add_infos(reply.infos, result.infos)
        return reply.SerializeToString()
    if any(terminated) or any(truncated):
        write_tensor(reply.terminal_observations, result.terminal_observations[result.terminated | result.truncated])
    for env, info in enumerate(result.infos):
        if info:
            reply.info_envs.append(env)
            reply.infos.append(info_to_proto(info))
    return reply.SerializeToString()


def decode(reply: pb.StepReply, num_envs: int) -> DecodedStep:
    """The step of `num_envs` envs a reply describes, from either layout; ValueError where it does not describe
    `num_envs` envs."""
    terminated, truncated = reply.terminated, reply.truncated
    if len(terminated) != num_envs or len(truncated) != num_envs:
        raise ValueError(f"a step reply for {len(terminated)} envs, expected {num_envs}")
    observations = from_tensor(reply.observations)  # the caller's own, writable, as DummyVecEnv's
    rewards = from_tensor(reply.rewards, writable=False)
    if not reply.compact:
        infos = [info_from_proto(info) for info in reply.infos]
        terminal: Any = from_tensor(reply.terminal_observations)
    else:
        infos = [{} for _ in range(num_envs)]
        for env, info in zip(reply.info_envs, reply.infos, strict=True):
            if env >= num_envs:
                raise ValueError(f"a step reply with an info for env {env} of {num_envs}")
            infos[env] = info_from_proto(info)
        ended = [env for env in range(num_envs) if terminated[env] or truncated[env]]
        terminal = dict(zip(ended, from_tensor(reply.terminal_observations), strict=True)) if ended else {}
    if len(infos) != num_envs:
        raise ValueError(f"a step reply with {len(infos)} infos for {num_envs} envs")
    return DecodedStep(observations, rewards, terminated, truncated, terminal, infos)
