"""A step's reply on the wire, in one place: the worker encodes it, RemoteVecEnv decodes it.

Two layouts (`StepReply` in proto/linguafluid.proto). Dense: a terminal-observation row and an info for every
env. Compact: only the rows of the envs whose episode ended and the infos of the envs that carry any, which on most
steps of most envs is none at all. A worker answers compact where the request asks (`StepRequest.compact_reply`);
an older worker ignores the flag and answers dense, which `decode` reads just as well.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.proto.tensors import from_tensor, write_tensor
from linguafluid.sim.batch import BatchStep, sb3_infos
from linguafluid.sim.messages import add_infos, info_from_proto, info_to_proto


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


def decode(reply: pb.StepReply, num_envs: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
    """(observations, rewards, dones, infos) as SB3's DummyVecEnv gives them, from either layout; ValueError where
    the reply does not describe `num_envs` envs."""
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
    dones, infos = sb3_infos(infos, terminated, truncated, terminal)
    return observations, rewards, dones, infos
