"""Any registered Gymnasium id through a real worker process: a derived task's envs stepped remotely equal the
same envs in-process and SB3's DummyVecEnv, bit for bit, for Discrete and Box action spaces."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from linguafluid.sim.batch import EnvBatch
from linguafluid.sim.tasks import task_for
from linguafluid.trainer.vecenvs.in_process import LocalVecEnv
from linguafluid.trainer.vecenvs.remote import RemoteVecEnv, WorkerError
from stable_baselines3.common.vec_env import DummyVecEnv

from tests.sim.workers import workers

CASES = {
    # id: (envs, steps: past at least one episode's end, a random action batch)
    "CartPole-v1": (3, 120, lambda rng, n: rng.integers(0, 2, n).astype(np.int64)),
    "MountainCarContinuous-v0": (2, 1010, lambda rng, n: rng.uniform(-1, 1, (n, 1)).astype(np.float32)),
    # a PDE from controlgym's suite: sensor noise from its own stream, its 100-step time limit as truncation
    "controlgym/Burgers-v0": (2, 210, lambda rng, n: rng.uniform(-1, 1, (n, 8)).astype(np.float32)),
}


@pytest.mark.parametrize("env_id", sorted(CASES))
def test_a_gymnasium_id_served_by_a_worker_steps_bit_for_bit(env_id: str) -> None:
    envs, steps, sample = CASES[env_id]
    task = task_for(env_id=env_id)
    with workers(task.name, [("g0", envs)], extra=["--env-id", env_id]) as procs:
        remote = RemoteVecEnv(task.name, connect=[procs[0].endpoint], timeout=5.0, env_id=env_id, make_kwargs={})
        local = LocalVecEnv(EnvBatch(task.make_vec(envs)))
        dummy = DummyVecEnv([lambda: gym.make(env_id) for _ in range(envs)])
        venvs = (remote, local, dummy)
        try:
            assert remote.action_space == dummy.action_space and remote.observation_space == dummy.observation_space
            for venv in venvs:
                venv.seed(11)
            first = [venv.reset() for venv in venvs]
            for other in first[1:]:
                np.testing.assert_array_equal(first[0], other)
            rng = np.random.default_rng(3)
            ended = 0
            for _ in range(steps):
                actions = sample(rng, envs)
                (obs_r, rew_r, done_r, info_r), *others = [venv.step(actions) for venv in venvs]
                for obs, rew, done, info in others:
                    np.testing.assert_array_equal(obs_r, obs)
                    np.testing.assert_array_equal(rew_r, rew)
                    np.testing.assert_array_equal(done_r, done)
                    for a, b in zip(info_r, info, strict=True):
                        assert a["TimeLimit.truncated"] == b["TimeLimit.truncated"]
                        if "terminal_observation" in b:
                            np.testing.assert_array_equal(a["terminal_observation"], b["terminal_observation"])
                ended += int(done_r.sum())
            assert ended >= envs  # every env's episode ended at least once: autoreset is covered
        finally:
            for venv in venvs:
                venv.close()


def test_discrete_actions_outside_the_space_are_refused_by_name() -> None:
    with workers("CartPole-v1", [("d0", 2)], extra=["--env-id", "CartPole-v1"]) as procs:
        remote = RemoteVecEnv("CartPole-v1", connect=[procs[0].endpoint], timeout=5.0)
        try:
            remote.reset()
            with pytest.raises(WorkerError, match=r"bad_action.*outside Discrete\(2\)"):
                remote.step(np.array([0, 2], dtype=np.int64))
            with pytest.raises(WorkerError, match=r"bad_action.*must be integers, not float32"):
                remote.step(np.array([0.0, 1.0], dtype=np.float32))
            obs, *_ = remote.step(np.array([1, 0], dtype=np.int64))  # and it keeps serving
            assert obs.shape == (2, 4)
        finally:
            remote.close()


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--env-id", "NoSuchEnv-v0"], "unknown env id 'NoSuchEnv-v0'"),
        (["--env-id", "CartPole-v1", "--import", "no_such_module"], "cannot import module 'no_such_module'"),
        (["--task", "nosuchtask"], "unknown task 'nosuchtask'; known: burgers, cylinder, pendulum"),
    ],
)
def test_an_unknown_id_task_or_module_is_one_line_of_error(arguments: list[str], message: str) -> None:
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-m", "linguafluid.sim", *arguments], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 2
    assert message in done.stderr and "Traceback" not in done.stderr


@pytest.mark.parametrize(
    "space",
    [
        gym.spaces.Discrete(3, start=-1),
        gym.spaces.MultiDiscrete([3, 5]),
        gym.spaces.MultiDiscrete([2, 4], start=[1, -2]),
        gym.spaces.Box(-2.0, 2.0, (1,), np.float32),
    ],
    ids=str,
)
def test_action_spaces_travel_in_the_spec_and_their_actions_are_checked(space: gym.spaces.Space) -> None:
    from linguafluid.proto import linguafluid_pb2 as pb
    from linguafluid.proto.messages import action_space_of, set_action_space
    from linguafluid.sim.actions import BadActionError, action_checker

    spec = pb.EnvSpec()
    set_action_space(spec, space)
    wire = pb.EnvSpec()
    wire.ParseFromString(spec.SerializeToString())
    assert action_space_of(wire) == space
    check = action_checker(space, num_envs=2)
    space.seed(0)
    actions = np.stack([space.sample() for _ in range(2)])
    np.testing.assert_array_equal(check(actions), actions)  # in range: through, bit for bit
    outside = actions.copy()
    outside.flat[0] = space.high.flat[0] + 1 if isinstance(space, gym.spaces.Box) else 99
    with pytest.raises(BadActionError, match="outside"):
        check(outside)
    with pytest.raises(BadActionError, match="shape"):
        check(actions[:1])


def test_a_space_that_cannot_be_served_is_named() -> None:
    from linguafluid.proto import linguafluid_pb2 as pb
    from linguafluid.proto.messages import set_action_space

    with pytest.raises(TypeError, match="a Dict action space cannot be served"):
        set_action_space(pb.EnvSpec(), gym.spaces.Dict({"a": gym.spaces.Discrete(2)}))
