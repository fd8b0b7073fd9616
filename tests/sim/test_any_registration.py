"""Any registration works: a class or a function as `entry_point`, an env without `render()`, an env whose `reset`
takes no `options`; through a task record, a real worker process, its frames and `prompts propose`."""

from __future__ import annotations

import time

import numpy as np
import pytest
import zenoh
from linguafluid.bus.session import open_session
from linguafluid.proto import keys
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.sim.tasks import task_for
from linguafluid.trainer.vecenvs.remote import RemoteVecEnv

import tests.sim.toy_envs  # noqa: F401  (registers the toy ids)
from tests.sim.workers import workers

IDS = ("Toy/ClassEntry-v0", "Toy/FunctionEntry-v0", "Toy/NoOptions-v0")
IMPORT = ["--import", "tests.sim.toy_envs"]


@pytest.mark.parametrize("env_id", IDS)
def test_each_registration_makes_envs_and_vector_envs_through_its_task(env_id: str) -> None:
    task = task_for(env_id=env_id, imports=["tests.sim.toy_envs"])
    assert task.frame_kwargs(env_id) == {}  # none renders: no render_mode asked for
    env = task.make()
    first, _ = env.reset(seed=3, options={"ignored": True})
    again, _ = env.reset(seed=3)
    np.testing.assert_array_equal(first, again)
    venv = task.make_vec(2)
    observations, _ = venv.reset(seed=[3, 4])
    np.testing.assert_array_equal(observations[0], first)
    for _ in range(25):  # past the 20-step time limit: the vector env resets it
        venv.step(np.ones((2, 1), np.float32))
    venv.close()


def test_a_worker_serves_an_env_without_render_and_says_so_in_one_line() -> None:
    env_id = "Toy/NoOptions-v0"
    task = task_for(env_id=env_id, imports=["tests.sim.toy_envs"])
    with workers(task.name, [("t0", 2)], extra=["--env-id", env_id, *IMPORT]) as procs:
        frames: list[pb.Frame] = []
        session: zenoh.Session = open_session(connect=[procs[0].endpoint], wait_s=30.0)
        subscriber = session.declare_subscriber(
            keys.frame_key(task.name, "t0"),
            lambda sample: frames.append(pb.Frame.FromString(sample.payload.to_bytes())),
        )
        remote = RemoteVecEnv(task.name, connect=[procs[0].endpoint], timeout=10.0)
        try:
            remote.reset()
            observations, rewards, _, _ = remote.step(np.zeros((2, 1), np.float32))
            assert observations.shape == (2, 1) and np.all(rewards <= 0)
            deadline = time.monotonic() + 15
            while not frames and time.monotonic() < deadline:
                remote.step(np.zeros((2, 1), np.float32))
                time.sleep(0.1)
        finally:
            remote.close()
            subscriber.undeclare()
            session.close()
        procs[0].process.terminate()
        log = procs[0].process.communicate(timeout=20)[1].decode()
    assert frames and frames[0].image == b"" and frames[0].worker == "t0"  # a frame without a picture: none to draw
    assert log.count("no frame for this env") == 1 and "Traceback" not in log, log


@pytest.mark.parametrize("env_id", IDS)
def test_propose_writes_judged_candidates_for_each_registration(env_id: str, embedder_url: str) -> None:
    """`prompts propose` on each toy registration, with a quantity that reads the action."""
    from linguafluid.client import RewardClient
    from linguafluid.spec import WeightedSpec
    from linguafluid.spec.quantities import parse_quantity
    from linguafluid.spec.weighted import spec_text
    from linguafluid.trainer.prompts.info_numbers import PREFIX
    from linguafluid.trainer.prompts.propose import propose

    quantities = [parse_quantity("distance=abs(obs[0])@0"), parse_quantity("push=abs(action[0])@0")]
    with RewardClient(embedder_url, timeout_s=120) as client:
        goal = "The point rests at the origin"
        run = propose(env_id, goal, quantities, client=client, imports=IMPORT[1:], rollout_steps=400, states=120)
    assert [c.rank for c in run.ranked] == list(range(1, len(run.ranked) + 1))
    # 39 of both quantities, 24 of each alone, those weighted in pairs, and 39 over the info's unnamed distance
    weighted = sum(isinstance(c.spec, WeightedSpec) for c in run.ranked)
    assert [q.name for q in run.info_numbers] == ["distance"] and weighted >= 1
    assert len(run.ranked) == 39 + 24 + weighted + 39
    named = [c for c in run.ranked if not c.name.startswith(PREFIX)]
    assert "distance" in spec_text(named[0].spec)  # the reward is -x^2: what ranks first reads x
    assert any("push" in spec_text(c.spec) for c in named)  # and candidates reading the action were judged
