"""Sim workers over real Zenoh sessions between real processes, and RemoteVecEnv against DummyVecEnv."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import gymnasium as gym
import numpy as np
import pytest
import zenoh
from linguafluid.bus.session import WAIT_BEFORE_DROP_US, open_session, zenoh_config
from linguafluid.local import free_port
from linguafluid.proto import keys
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.sim.batch import EnvBatch
from linguafluid.sim.tasks import TASKS
from linguafluid.trainer.vecenvs.in_process import LocalVecEnv
from linguafluid.trainer.vecenvs.remote import RemoteVecEnv, WorkerError
from stable_baselines3.common.vec_env import DummyVecEnv

from tests.sim.workers import WorkerProcess, remote, workers


def test_remote_matches_dummy_vec_env_bit_for_bit() -> None:
    with workers("pendulum", [("w0", 2), ("w1", 2)]) as procs:
        env = remote(procs)
        local = DummyVecEnv([lambda: gym.make("Pendulum-v1") for _ in range(4)])
        try:
            assert env.num_envs == 4 and env.workers == ["w0", "w1"]
            assert env.observation_space == local.observation_space and env.action_space == local.action_space
            env.seed(123)
            local.seed(123)
            np.testing.assert_array_equal(env.reset(), local.reset())
            rng = np.random.default_rng(0)
            ended = 0
            for _ in range(450):  # more than two 200-step episodes: auto-reset included
                actions = rng.uniform(-2, 2, (4, 1)).astype(np.float32)
                obs_r, rew_r, done_r, info_r = env.step(actions)
                obs_l, rew_l, done_l, info_l = local.step(actions)
                assert obs_r.dtype == obs_l.dtype and rew_r.dtype == rew_l.dtype
                np.testing.assert_array_equal(obs_r, obs_l)
                np.testing.assert_array_equal(rew_r, rew_l)
                np.testing.assert_array_equal(done_r, done_l)
                for a, b in zip(info_r, info_l, strict=True):
                    assert a.keys() == b.keys()
                    assert a["TimeLimit.truncated"] == b["TimeLimit.truncated"]
                    if "terminal_observation" in b:
                        np.testing.assert_array_equal(a["terminal_observation"], b["terminal_observation"])
                        ended += 1
            assert ended == 8
        finally:
            env.close()
            local.close()


def test_worker_started_after_the_client_is_discovered() -> None:
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    late: WorkerProcess | None = None

    def start_late() -> None:
        nonlocal late
        time.sleep(1.0)
        late = WorkerProcess("pendulum", 3, "late", port=port)

    import threading

    starter = threading.Thread(target=start_late)
    starter.start()
    try:
        env = RemoteVecEnv("pendulum", connect=[endpoint], discovery_timeout=60)
        assert env.workers == ["late"] and env.num_envs == 3
        assert env.reset().shape == (3, 3)
        env.close()
    finally:
        starter.join()
        if late is not None:
            late.stop()


def test_a_publication_waits_out_a_busy_moment_before_zenoh_drops_it(tmp_path, monkeypatch) -> None:
    """The state stream below loses updates on a loaded machine at Zenoh's 1 ms; every session and a config file's
    alike wait WAIT_BEFORE_DROP_US for a free batch."""
    key = "transport/link/tx/queue/congestion_control/drop/wait_before_drop"
    assert json.loads(zenoh.Config().get_json(key)) < WAIT_BEFORE_DROP_US  # Zenoh's own default is shorter
    config_file = tmp_path / "zenoh.json5"
    config_file.write_text("{transport: {link: {tx: {queue: {congestion_control: {drop: {wait_before_drop: 1}}}}}}}")
    for config in ("", str(config_file)):
        monkeypatch.setenv("LF_ZENOH_CONFIG", config)
        assert json.loads(zenoh_config(connect=["tcp/127.0.0.1:7447"]).get_json(key)) == WAIT_BEFORE_DROP_US


def test_state_stream_and_sigterm() -> None:
    with workers("pendulum", [("chatty", 2)]) as procs, open_session(connect=[procs[0].endpoint]) as session:
        updates: list[pb.StateUpdate] = []

        def collect(sample: zenoh.Sample) -> None:
            update = pb.StateUpdate()
            update.ParseFromString(sample.payload.to_bytes())
            updates.append(update)

        subscriber = session.declare_subscriber(keys.states_pattern("pendulum"), collect)
        env = remote(procs, session=session)
        env.reset()

        def wait_for(condition) -> None:
            deadline = time.monotonic() + 30  # generous: on a loaded 2-core machine delivery can lag the replies
            while not condition() and time.monotonic() < deadline:
                time.sleep(0.05)

        # A publication reaches only the subscribers whose declaration the worker already knows: step until an
        # update arrives and the last warm-up step's has too; from then on every step's update must arrive, in order.
        warmup = 0
        while not updates and warmup < 600:
            env.step(np.zeros((2, 1), np.float32))
            warmup += 1
            time.sleep(0.05)
        wait_for(lambda: updates and updates[-1].total_steps == 2 * warmup)
        assert updates and updates[-1].total_steps == 2 * warmup, "the state stream never reached the subscriber"
        del updates[:]
        for _ in range(5):
            env.step(np.zeros((2, 1), np.float32))
        wait_for(lambda: len(updates) >= 5)
        subscriber.undeclare()
        assert [u.total_steps for u in updates] == [2 * (warmup + i) for i in range(1, 6)]
        assert updates[-1].worker == "chatty" and updates[-1].task == "pendulum"
        assert procs[0].stop() == 0  # SIGTERM: clean exit


def test_burgers_worker_serves_its_vector_env_bit_for_bit() -> None:
    """The worker steps BurgersVectorEnv (one solver call for its 3 envs). Remote training (RemoteVecEnv), local
    training (LocalVecEnv on the same SimTask.make_vec) and DummyVecEnv over 3 single envs see the same thing, bit
    for bit, across the episode's end (SB3's terminal_observation and TimeLimit.truncated included)."""
    with workers("burgers", [("b0", 3)]) as procs:
        remote = RemoteVecEnv("burgers", connect=[procs[0].endpoint], timeout=5.0, env_id="LinguaFluid/Burgers-v0")
        local = LocalVecEnv(EnvBatch(TASKS["burgers"].make_vec(3)))
        dummy = DummyVecEnv([lambda: gym.make("LinguaFluid/Burgers-v0") for _ in range(3)])
        venvs = (remote, local, dummy)
        try:
            for venv in venvs:
                venv.seed(5)
            first = [venv.reset() for venv in venvs]
            np.testing.assert_array_equal(first[0], first[2])
            np.testing.assert_array_equal(first[1], first[2])
            rng = np.random.default_rng(1)
            for step in range(101):
                actions = rng.uniform(-1, 1, (3, 8)).astype(np.float32)
                (obs_r, rew_r, done_r, info_r), *others = [venv.step(actions) for venv in venvs]
                for obs, rew, done, info in others:
                    np.testing.assert_array_equal(obs_r, obs)
                    np.testing.assert_array_equal(rew_r, rew)
                    assert rew_r.dtype == rew.dtype == np.float32
                    np.testing.assert_array_equal(done_r, done)
                    assert info_r[0]["observation_l2"] == info[0]["observation_l2"]
                    if step == 99:
                        np.testing.assert_array_equal(
                            info_r[1]["terminal_observation"], info[1]["terminal_observation"]
                        )
                        assert info_r[2]["TimeLimit.truncated"] and info[2]["TimeLimit.truncated"]
                assert done_r.all() == (step == 99)
            assert info_r[0]["state"].shape == (256,)
        finally:
            for venv in venvs:
                venv.close()


def test_a_worker_serving_another_version_of_the_env_is_refused_by_name() -> None:
    with workers("cylinder", [("v0", 1)], extra=["--env-id", "LinguaFluid/CylinderWake-v0"]) as procs:
        with pytest.raises(
            WorkerError, match=r"'v0'.*CylinderWake-v0.*needs LinguaFluid/CylinderWake-v1: start it with --env-id"
        ):
            RemoteVecEnv("cylinder", connect=[procs[0].endpoint], timeout=5.0, env_id="LinguaFluid/CylinderWake-v1")
        env = RemoteVecEnv("cylinder", connect=[procs[0].endpoint], timeout=5.0, env_id="LinguaFluid/CylinderWake-v0")
        try:
            assert env.specs["v0"].env_id == "LinguaFluid/CylinderWake-v0" and env.specs["v0"].max_episode_steps == 30
        finally:
            env.close()


def test_workers_build_the_envs_the_config_asks_for() -> None:
    """Train and evaluate must build the same env: a worker made with other make arguments is refused by name."""
    with workers("burgers", [("noisy", 1)], extra=["--env", "sensor_noise=0.5"]) as procs:
        env = RemoteVecEnv("burgers", connect=[procs[0].endpoint], timeout=5.0, make_kwargs={"sensor_noise": 0.5})
        noisy = DummyVecEnv([lambda: gym.make("LinguaFluid/Burgers-v0", sensor_noise=0.5)])
        clean = DummyVecEnv([lambda: gym.make("LinguaFluid/Burgers-v0")])
        try:
            for venv in (env, noisy, clean):
                venv.seed(1)
            served = env.reset()
            np.testing.assert_allclose(served, noisy.reset(), atol=1e-6)  # the argument reached the env
            assert not np.allclose(served, clean.reset(), atol=1e-3)
        finally:
            for venv in (env, noisy, clean):
                venv.close()
        with pytest.raises(WorkerError, match=r"'noisy'.*sensor_noise.*start it with no --env flags"):
            RemoteVecEnv("burgers", connect=[procs[0].endpoint], timeout=5.0, make_kwargs={})


def test_worker_cli_rejects_bad_arguments() -> None:
    result = subprocess.run([sys.executable, "-m", "linguafluid.sim", "--task", "nope"], capture_output=True, text=True)
    assert result.returncode == 2 and "unknown task 'nope'; known: burgers, cylinder, pendulum" in result.stderr
    other = ["--task", "pendulum", "--env-id", "LinguaFluid/Burgers-v0"]
    result = subprocess.run([sys.executable, "-m", "linguafluid.sim", *other], capture_output=True, text=True)
    assert result.returncode == 2 and "task 'pendulum' runs Pendulum-v1, not 'LinguaFluid/Burgers-v0'" in result.stderr


def test_watch_prints_a_live_summary_per_worker() -> None:
    with workers("pendulum", [("seen", 2)]) as procs:
        watch = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "linguafluid.sim.watch",
                "--task",
                "pendulum",
                "--connect",
                procs[0].endpoint,
                "--interval",
                "0.5",
                "--count",
                "8",
            ],
            stdout=subprocess.PIPE,
            text=True,
        )
        env = remote(procs)
        env.reset()
        deadline = time.monotonic() + 3.5
        while time.monotonic() < deadline:
            env.step(np.zeros((2, 1), np.float32))
        env.close()
        output, _ = watch.communicate(timeout=30)
    rows = [line.split() for line in output.splitlines() if line.startswith("pendulum")]
    assert rows, output
    _, worker, rate, steps, episodes = rows[-1][:5]
    assert worker == "seen" and float(rate) > 0 and int(steps) > 400 and int(episodes) >= 2


@pytest.mark.parametrize("ending", ["sys.exit(0)", "raise RuntimeError('a bug in the script')"])
def test_a_script_that_forgets_close_still_exits(ending: str) -> None:
    """A RemoteVecEnv made, reset and left open by a script that exits or raises: the interpreter still ends (no
    Zenoh callback thread holds it), well within the timeout."""
    script = (
        "import sys\n"
        "from linguafluid.trainer.vecenvs.remote import RemoteVecEnv\n"
        "env = RemoteVecEnv('pendulum', connect=[sys.argv[1]], timeout=5.0)\n"
        "env.reset()\n"
        "print('reset', flush=True)\n"
        f"{ending}\n"
    )
    with workers("pendulum", [("open", 1)]) as procs:
        done = subprocess.run(
            [sys.executable, "-c", script, procs[0].endpoint], capture_output=True, text=True, timeout=60
        )
    assert done.stdout == "reset\n", done.stderr[-500:]  # it got as far as the open, reset env
    assert done.returncode == (0 if ending.startswith("sys.exit") else 1), done.stderr[-500:]
    assert ending.startswith("sys.exit") or "RuntimeError: a bug in the script" in done.stderr


def test_remote_vec_env_is_a_context_manager() -> None:
    with workers("pendulum", [("ctx", 1)]) as procs:
        with RemoteVecEnv("pendulum", connect=[procs[0].endpoint], timeout=5.0) as env:
            assert env.reset().shape == (1, 3)
        assert env.session is None  # closed on the way out
