"""The trainer's progress on Zenoh: a TrainerProgress on `lf/train/<run>/progress` after every rollout, for the
dashboard (or anyone). Publishing is best effort: a trainer without a reachable Zenoh endpoint trains as before."""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence

import zenoh
from linguafluid.bus.session import open_session
from linguafluid.proto import keys
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.settings import ZenohSettings

log = logging.getLogger("linguafluid.trainer")
NAN = math.nan


class ProgressPublisher:
    """Owns one publisher on the run's progress key (and the session, when it opened one)."""

    def __init__(self, session: zenoh.Session, run: str, *, owns_session: bool = False) -> None:
        self.run = run
        self._session = session
        self._owns_session = owns_session
        self._publisher = session.declare_publisher(keys.progress_key(run))

    @classmethod
    def open(cls, run: str, *, connect: Sequence[str] | None, local: bool) -> ProgressPublisher | None:
        """A publisher on its own session, or None where there is nowhere to publish: local envs and no endpoint
        (--connect or LF_ZENOH_CONNECT). A session that cannot be opened is logged, never fatal."""
        endpoints = list(connect or []) or ZenohSettings().connect_endpoints
        if local and not endpoints:
            return None
        try:
            session = open_session(connect=endpoints, wait_s=10.0)
        except (ConnectionError, zenoh.ZError) as error:
            log.warning("progress will not be published: %s", error)
            return None
        return cls(session, run, owns_session=True)

    def publish(self, progress: pb.TrainerProgress) -> None:
        try:
            self._publisher.put(progress.SerializeToString())
        except zenoh.ZError as error:  # a router restarting: the next rollout publishes again
            log.debug("progress not published: %s", error)

    def close(self) -> None:
        self._publisher.undeclare()
        if self._owns_session:
            self._session.close()


def progress_message(
    *,
    run: str,
    task: str,
    reward: str,
    steps: int,
    total_steps: int,
    steps_per_second: float,
    returns: Sequence[float],
    semantic_reward: float | None,
    explained_variance: float | None,
    cache_hit_rate: float | None,
    samples: Sequence[tuple[str, float, float]] = (),
) -> pb.TrainerProgress:
    """The message; a figure that does not exist yet (no episode finished, physical reward) is NaN."""
    message = pb.TrainerProgress(
        run=run,
        task=task,
        reward=reward,
        steps=steps,
        total_steps=total_steps,
        steps_per_second=steps_per_second,
        physical_return=sum(returns) / len(returns) if returns else NAN,
        semantic_reward=NAN if semantic_reward is None else semantic_reward,
        explained_variance=NAN if explained_variance is None else explained_variance,
        cache_hit_rate=NAN if cache_hit_rate is None else cache_hit_rate,
        unix_time=time.time(),
    )
    for sentence, semantic, physical in samples:
        message.samples.add(sentence=sentence, semantic_reward=semantic, physical_reward=physical)
    return message
