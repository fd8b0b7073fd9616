"""Sim workers that fail, hang, die or are flooded, over real Zenoh sessions between real processes: the trainer
hears of it quickly, by name, and a worker keeps serving what it can."""

from __future__ import annotations

import os
import signal
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
import zenoh
from linguafluid.bus.session import MAX_MESSAGE_BYTES, open_session
from linguafluid.proto import keys
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.proto.messages import ERROR_ENCODING, error_from_bytes
from linguafluid.proto.tensors import to_tensor
from linguafluid.trainer.vecenvs.remote import WorkerError

from tests.sim.workers import remote, workers


def test_worker_killed_mid_step_is_reported_quickly() -> None:
    with workers("pendulum", [("steady", 2), ("doomed", 2)]) as procs:
        env = remote(procs)
        try:
            env.reset()
            env.step(np.zeros((4, 1), np.float32))
            procs[1].process.send_signal(signal.SIGKILL)
            procs[1].process.wait()
            start = time.monotonic()
            with pytest.raises(WorkerError, match="doomed"):
                env.step(np.zeros((4, 1), np.float32))
            assert time.monotonic() - start < 2.0
        finally:
            env.close()


def test_a_dead_worker_is_noticed_through_its_liveliness_token() -> None:
    """Killed between two steps: the token's removal, not a query timeout, fails the next step at once."""
    with workers("pendulum", [("steady", 1), ("gone", 1)]) as procs:
        env = remote(procs)
        try:
            env.reset()
            procs[1].process.send_signal(signal.SIGKILL)
            procs[1].process.wait()
            deadline = time.monotonic() + 5
            while "gone" not in env.lost_workers() and time.monotonic() < deadline:
                time.sleep(0.01)
            start = time.monotonic()
            with pytest.raises(WorkerError, match=r"'gone'.*liveliness token is gone"):
                env.step(np.zeros((2, 1), np.float32))
            assert time.monotonic() - start < 0.2  # no query was sent, so none timed out
        finally:
            env.close()


def test_a_wildcard_liveliness_token_names_no_worker_and_discovery_skips_it() -> None:
    """A session that declares `lf/sim/pendulum/*` (and takes it back) is not a worker: the trainer finds the real
    one, trains on it, and loses nothing when the token goes."""
    with workers("pendulum", [("real", 2)]) as procs:
        intruder = open_session(connect=[procs[0].endpoint], wait_s=30.0)
        token = intruder.liveliness().declare_token(keys.workers_pattern("pendulum"))
        try:
            env = remote(procs)
            try:
                assert env.workers == ["real"]
                env.reset()
                token.undeclare()
                time.sleep(0.3)
                env.step(np.zeros((2, 1), np.float32))
                assert env.lost_workers() == []
            finally:
                env.close()
        finally:
            intruder.close()


def test_hung_worker_is_reported_quickly() -> None:
    with workers("pendulum", [("sleepy", 1)]) as procs:
        env = remote(procs)
        try:
            env.reset()
            os.kill(procs[0].process.pid, signal.SIGSTOP)  # alive but not answering
            start = time.monotonic()
            with pytest.raises(WorkerError, match=r"sleepy.*no reply"):
                env.step(np.zeros((1, 1), np.float32))
            assert time.monotonic() - start < 2.0
        finally:
            os.kill(procs[0].process.pid, signal.SIGCONT)
            env.close()


def raw_query(session: zenoh.Session, key: str, payload: bytes) -> tuple[bool, bytes]:
    for reply in session.get(key, payload=payload, timeout=5):
        if reply.ok is not None:
            return True, reply.ok.payload.to_bytes()
        return False, reply.err.payload.to_bytes()
    raise AssertionError(f"no reply on {key}")


def test_bad_requests_get_error_replies_and_the_worker_keeps_serving() -> None:
    with workers("pendulum", [("strict", 2)]) as procs, open_session(connect=[procs[0].endpoint]) as session:
        env = remote(procs, session=session)
        env.reset()
        step_key = keys.operation_key("pendulum", "strict", "step")
        cases = {
            "wrong shape": to_tensor(np.zeros((3, 1), np.float32)),
            "NaN": to_tensor(np.full((2, 1), np.nan, np.float32)),
            "outside": to_tensor(np.full((2, 1), 5.0, np.float32)),
            "integers": to_tensor(np.zeros((2, 1), np.int64)),
            "truncated bytes": pb.Tensor(data=b"\x00" * 3, shape=[2, 1], dtype="float32"),
        }
        for what, tensor in cases.items():
            request = pb.StepRequest(seq=1, actions=tensor, lease=env._lease)  # the lease holder's own requests
            ok, payload = raw_query(session, step_key, request.SerializeToString())
            error = error_from_bytes(payload)
            assert not ok and error.code == "bad_action" and error.message, what
        ok, payload = raw_query(session, step_key, b"\xff\xff not protobuf")
        assert not ok and error_from_bytes(payload).code == "bad_request"
        ok, payload = raw_query(session, keys.operation_key("pendulum", "strict", "explode"), b"")
        assert not ok and error_from_bytes(payload).code == "unknown_operation"
        # a payload longer than any request of this worker (2 envs x 1 action) is refused unread
        ok, payload = raw_query(session, step_key, b"\x00" * (1024 * 1024))
        assert not ok and error_from_bytes(payload).code == "too_large"
        with pytest.raises(WorkerError, match="bad_action"):
            env.step(np.full((2, 1), 3.0, np.float32))
        observations, *_ = env.step(np.zeros((2, 1), np.float32))  # still serving
        assert observations.shape == (2, 3)
        env.close()


def test_a_flood_of_huge_payloads_is_refused_unread_and_the_worker_stays_responsive() -> None:
    """16 concurrent 4 MB step payloads: each refused before it is parsed or queued; a spec query meanwhile is
    answered at once."""
    with workers("pendulum", [("flooded", 1)]) as procs, open_session(connect=[procs[0].endpoint]) as session:
        env = remote(procs, session=session)
        env.reset()
        step_key = keys.operation_key("pendulum", "flooded", "step")
        huge = b"\x00" * (4 * 1024 * 1024)
        with ThreadPoolExecutor(16) as pool:
            floods = [pool.submit(raw_query, session, step_key, huge) for _ in range(16)]
            start = time.monotonic()
            ok, _ = raw_query(session, keys.operation_key("pendulum", "flooded", "spec"), b"")
            spec_seconds = time.monotonic() - start
            answers = [future.result() for future in floods]
        assert ok and spec_seconds < 1.0
        assert all(not ok and error_from_bytes(payload).code == "too_large" for ok, payload in answers)
        # far beyond Zenoh's own bound the message never reaches the worker: no answer, and the worker serves on.
        # Near the bound Zenoh's check is loose (12 MiB has got through at 8 MiB), and the worker's too_large is
        # the guard there; at 4x the bound every probe was dropped.
        replies = list(session.get(step_key, payload=b"\x00" * (4 * MAX_MESSAGE_BYTES), timeout=2))
        assert replies and all(r.ok is None and r.err.encoding != ERROR_ENCODING for r in replies)  # Zenoh's timeout
        observations, *_ = env.step(np.zeros((1, 1), np.float32))
        assert observations.shape == (1, 3)
        env.close()


def test_a_flooded_worker_drops_the_oldest_queries_at_once_and_the_trainer_retries() -> None:
    """A flood of step queries overflows the worker's 64-query channel: the ones it drops end at once with no reply
    (not after their 10 s timeout), the others are answered; a trainer's step sent into the flood is sent again
    until it is served, and succeeds. The worker is paused (SIGSTOP) while each flood is sent, so the whole flood
    meets its channel at once when it resumes, however slowly this machine sends it."""
    with workers("pendulum", [("busy", 1)]) as procs, open_session(connect=[procs[0].endpoint]) as session:
        env = remote(procs, session=session, timeout=10.0)
        env.reset()
        flood = session.declare_querier(keys.operation_key("pendulum", "busy", "step"), timeout=10.0)
        actions = to_tensor(np.zeros((1, 1), np.float32))
        request = pb.StepRequest(seq=0, actions=actions, lease=env._lease).SerializeToString()  # the holder's
        # The trainer's step is dropped unless the worker's loop reaches it before 64 newer queries arrive, which a
        # loop slower than Zenoh's receiving thread rarely does: a few floods make it certain.
        for _ in range(5):
            procs[0].process.send_signal(signal.SIGSTOP)
            try:
                handlers = [flood.get(payload=request) for _ in range(500)]
                env.step_async(np.zeros((1, 1), np.float32))
                handlers += [flood.get(payload=request) for _ in range(500)]  # the trainer's query sits in the flood
            finally:
                procs[0].process.send_signal(signal.SIGCONT)
            start = time.monotonic()
            observations, rewards, *_ = env.step_wait()
            answers = [list(handler) for handler in handlers]
            seconds = time.monotonic() - start
            dropped = sum(not replies for replies in answers)
            assert dropped > 0 and seconds < 10.0, f"{dropped} dropped in {seconds:.1f} s"
            assert all(replies[0].ok is not None for replies in answers if replies)
            assert observations.shape == (1, 3) and np.isfinite(rewards).all()
            if env.overload_retries > 0:
                break
        flood.undeclare()
        assert env.overload_retries > 0, "the trainer's step was never dropped, so its retry went untested"
        env.close()
