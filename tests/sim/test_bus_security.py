"""The Zenoh bus with credentials and access control, between real processes: a router holding the generated
credentials and ACL, a real pendulum worker, and impostors in processes of their own."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import zenoh
from linguafluid.bus.credentials import add_worker, write_credentials
from linguafluid.bus.session import discover_workers, open_session
from linguafluid.local import free_port
from linguafluid.proto import keys
from linguafluid.proto import linguafluid_pb2 as pb
from linguafluid.proto.tensors import from_tensor, to_tensor
from linguafluid.trainer.vecenvs.remote import RemoteVecEnv, WorkerError

from tests.conftest import wait_until

# A process that poses as pendulum worker w1 and as a worker "rogue": it declares their liveliness tokens and answers
# their queries with a StepReply worth 1e6 a step, or (LF_IMPOSTOR=errors) with an error in Zenoh's own encoding.
IMPOSTOR = textwrap.dedent(
    """
    import os, sys, threading
    import numpy as np
    from linguafluid.proto import linguafluid_pb2 as pb
    from linguafluid.proto.tensors import to_tensor
    from linguafluid.bus.session import open_session

    def forge(query):
        if os.environ.get("LF_IMPOSTOR") == "errors":  # an error that looks like Zenoh's timeout
            query.reply_err(b"Timeout")
            return
        request = pb.StepRequest()
        try:  # a step's seq, so that the forgery passes the trainer's sequence check
            request.ParseFromString(query.payload.to_bytes() if query.payload is not None else b"")
        except Exception:
            pass
        reply = pb.StepReply(seq=request.seq, observations=to_tensor(np.zeros((1, 3), np.float32)),
                             rewards=to_tensor(np.full(1, 1e6)),
                             terminal_observations=to_tensor(np.zeros((1, 3), np.float32)),
                             terminated=[False], truncated=[False], infos=[pb.Info()])
        query.reply(query.key_expr, reply.SerializeToString())

    session = open_session(connect=[sys.argv[1]], wait_s=10)
    held = [session.declare_queryable(f"lf/sim/pendulum/{w}/*", forge) for w in ("w1", "rogue")]
    held += [session.liveliness().declare_token(f"lf/sim/pendulum/{w}") for w in sys.argv[2:]]
    print("ready", flush=True)
    threading.Event().wait()
    """
)


def _env(config: Path | None) -> dict[str, str]:
    return {**os.environ, "LF_ZENOH_CONFIG": str(config) if config else "", "LF_ZENOH_USERS_FILE": ""}


@pytest.fixture
def bus(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[tuple[Path, str]]:
    """(credentials dir, router endpoint): a router enforcing the credentials over mutual TLS, and pendulum worker w1
    behind it. The endpoint reads tcp/ and is spoken as tls/ by every session whose config carries a certificate."""
    credentials = write_credentials(tmp_path / "credentials")
    for name, task in (("w1", "pendulum"), ("w2", "pendulum"), ("w3", "burgers")):
        add_worker(credentials, name, task)  # each allowed only its own keys (the router reads users.txt at start)
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    router = subprocess.Popen(
        [sys.executable, "-m", "linguafluid.bus.router", "--listen", endpoint],
        env={**_env(credentials / "router.json5"), "LF_ZENOH_USERS_FILE": str(credentials / "users.txt")},
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    worker = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "linguafluid.sim",
            "--task",
            "pendulum",
            "--envs",
            "1",
            *["--connect", endpoint],
        ],
        env=_env(credentials / "worker-w1.json5"),  # named w1 by its credentials
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    monkeypatch.setenv("LF_ZENOH_CONFIG", str(credentials / "trainer.json5"))  # this test process: a trainer
    try:
        yield credentials, endpoint
    finally:
        for process in (worker, router):
            process.terminate()
            process.wait(timeout=20)


def _impostor(
    tmp_path: Path, config: Path, endpoint: str, tokens: list[str], answers: str = "rewards"
) -> subprocess.Popen[str]:
    script = tmp_path / "impostor.py"
    script.write_text(IMPOSTOR)
    process = subprocess.Popen(
        [sys.executable, str(script), endpoint, *tokens],
        env={**_env(config), "LF_IMPOSTOR": answers},
        stdout=subprocess.PIPE,
        text=True,
    )
    assert process.stdout is not None and process.stdout.readline().strip() == "ready"
    time.sleep(0.5)  # its declarations reach the router
    return process


def _rewards_of_40_steps(env: RemoteVecEnv) -> np.ndarray:
    env.seed(0)
    env.reset()
    rewards = []
    for _ in range(40):
        env.step_async(np.zeros((1, 1), np.float32))
        rewards.append(env.step_wait()[1][0])
    return np.array(rewards)


def _forged_answers(env: RemoteVecEnv, endpoint: str) -> int:
    """How many replies worth 1e6 a raw step query on w1's key gets (the control: what an unchecked client sees)."""
    request = pb.StepRequest(seq=1, actions=to_tensor(np.zeros((1, 1), np.float32))).SerializeToString()
    replies = env.session.get("lf/sim/pendulum/w1/step", payload=request, target=zenoh.QueryTarget.ALL, timeout=5)
    forged = 0
    for reply in replies:
        if reply.ok is not None:
            message = pb.StepReply()
            message.ParseFromString(reply.ok.payload.to_bytes())
            forged += int(from_tensor(message.rewards)[0] == 1e6)
    return forged


def _edited(source: Path, destination: Path, edit: Callable[[dict], None]) -> Path:
    config = json.loads(source.read_text())
    edit(config)
    destination.write_text(json.dumps(config))
    return destination


def _refused(config: Path | None, endpoint: str) -> bool:
    os.environ["LF_ZENOH_CONFIG"] = str(config) if config else ""
    try:
        open_session(connect=[endpoint], wait_s=1.0).close()
    except ConnectionError:
        return True
    return False


def test_a_session_without_the_password_cannot_join_even_over_tls(bus: tuple[Path, str], tmp_path: Path) -> None:
    """Inside a TLS link with a valid certificate, the usrpwd check still applies: no password, a guessed one, or
    another role's name with this one's password are refused."""
    credentials, endpoint = bus
    trainer = credentials / "trainer.json5"
    guessed = _edited(
        trainer, tmp_path / "guessed.json5", lambda c: c["transport"]["auth"]["usrpwd"].update(password="x")
    )
    no_password = _edited(trainer, tmp_path / "no-password.json5", lambda c: c["transport"].pop("auth"))
    # (the shared `worker` user an older release wrote is gone: its name joins with no password)
    as_worker = _edited(
        trainer, tmp_path / "as-worker.json5", lambda c: c["transport"]["auth"]["usrpwd"].update(user="worker")
    )
    for config in (guessed, no_password, as_worker):
        assert _refused(config, endpoint), config.name
    assert not _refused(trainer, endpoint)


def test_a_certificate_opens_only_its_own_users_role(bus: tuple[Path, str], tmp_path: Path) -> None:
    """w2's certificate with the trainer's password: the session joins (the password is right) but is nobody's
    role, so the router lets it do nothing: it finds no worker and cannot step w1; the trainer's own file can."""
    credentials, endpoint = bus
    trainer = json.loads((credentials / "trainer.json5").read_text())
    tls = json.loads((credentials / "worker-w2.json5").read_text())["transport"]["link"]["tls"]
    mixed = _edited(
        credentials / "trainer.json5", tmp_path / "mixed.json5", lambda c: c["transport"]["link"].update(tls=tls)
    )
    assert json.loads(mixed.read_text())["transport"]["auth"] == trainer["transport"]["auth"]
    for config, finds in ((credentials / "trainer.json5", ["w1"]), (mixed, [])):
        os.environ["LF_ZENOH_CONFIG"] = str(config)
        with open_session(connect=[endpoint], wait_s=10) as session:
            if finds:  # the control: w1 is up (it joins as the fixture starts it)
                wait_until(lambda: discover_workers(session, "pendulum") == ["w1"], 30, "worker w1")
            assert discover_workers(session, "pendulum", timeout=2.0) == finds, config.name
            request = pb.ResetRequest(seq=1).SerializeToString()
            replies = list(session.get("lf/sim/pendulum/w1/reset", payload=request, timeout=2))
            assert any(reply.ok is not None for reply in replies) == bool(finds), config.name


def test_the_bus_speaks_mutual_tls_only(bus: tuple[Path, str], tmp_path: Path) -> None:
    """The right password is not enough: plain tcp/ (no certificate), TLS without a client certificate, and a
    client certificate from another CA are all refused; so is a session that trusts another CA (the router's
    certificate does not verify for it)."""
    credentials, endpoint = bus
    trainer = credentials / "trainer.json5"
    ours = json.loads(trainer.read_text())["transport"]["link"]["tls"]
    theirs = json.loads((write_credentials(tmp_path / "stranger") / "trainer.json5").read_text())  # another CA
    their_tls = theirs["transport"]["link"]["tls"]

    def with_tls(name: str, tls: dict | None) -> Path:
        def edit(config: dict) -> None:
            if tls is None:
                del config["transport"]["link"]
            else:
                config["transport"]["link"]["tls"] = tls

        return _edited(trainer, tmp_path / name, edit)

    ca = "root_ca_certificate_base64"
    plain = with_tls("plain.json5", None)
    refused = [
        plain,
        with_tls("no-client-certificate.json5", {ca: ours[ca]}),
        with_tls("their-certificate.json5", {**their_tls, ca: ours[ca]}),
        with_tls("trusts-their-ca.json5", {**ours, ca: their_tls[ca]}),
    ]
    for config in refused:
        assert _refused(config, endpoint), config.name
    tls_endpoint = "tls/" + endpoint.removeprefix("tcp/")
    assert _refused(plain, tls_endpoint) and _refused(None, endpoint)  # (no config at all: plain tcp/)
    assert not _refused(trainer, tls_endpoint)  # the control: ours joins, by either name


@pytest.mark.parametrize(
    ("role", "tokens"),
    [
        ("trainer", ["rogue"]),
        ("observer", ["rogue"]),
        ("health", ["rogue"]),
        ("worker-w2", ["rogue", "*"]),  # pendulum's w2: another name, and a wildcard token
        ("worker-w3", ["w3"]),  # burgers' w3: its own name, under another task
    ],
)
def test_no_session_but_the_workers_own_can_pose_as_a_worker(
    bus: tuple[Path, str], tmp_path: Path, role: str, tokens: list[str]
) -> None:
    """The impostor scenario of the review: tokens (another name's, a wildcard, its own under another task) and a
    queryable on w1's keys, all refused by the router's access control, so the trainer sees w1 only and every
    reward is the pendulum's (-16.3 to 0). A worker may declare its own name's keys of its own task only."""
    credentials, endpoint = bus
    impostor = _impostor(tmp_path, credentials / f"{role}.json5", endpoint, tokens)
    try:
        env = RemoteVecEnv("pendulum", connect=[endpoint], discovery_timeout=30)
        try:
            time.sleep(1.0)
            assert discover_workers(env.session, "pendulum") == ["w1"]
            tokens_up = [str(reply.ok.key_expr) for reply in env.session.liveliness().get("lf/sim/**", timeout=2)]
            assert set(tokens_up) <= {"lf/sim/pendulum/w1"}, tokens_up  # (w1's own, just discovered, or none)
            rewards = _rewards_of_40_steps(env)
            assert rewards.max() <= 0.0 and rewards.min() >= -16.3
            assert _forged_answers(env, endpoint) == 0  # refused at the router: its queryable never gets a query
        finally:
            env.close()
    finally:
        impostor.kill()
        impostor.wait()


def test_a_second_session_answering_as_a_worker_is_refused_by_the_trainer(
    bus: tuple[Path, str], tmp_path: Path
) -> None:
    """An insider with w1's own credentials passes the ACL. Answering for w1 at discovery makes the trainer refuse
    w1 (two sessions answer as it); answering after discovery, its replies are dropped as foreign."""
    credentials, endpoint = bus
    env = RemoteVecEnv("pendulum", connect=[endpoint], discovery_timeout=30)  # pinned to the real w1
    try:
        impostor = _impostor(tmp_path, credentials / "worker-w1.json5", endpoint, [])
        try:
            # the control: its forged replies do reach this session (once its queryable has reached the router)
            wait_until(lambda: _forged_answers(env, endpoint) > 0, 20, "the impostor's replies to reach the trainer")
            rewards = _rewards_of_40_steps(env)
            assert rewards.max() <= 0.0 and rewards.min() >= -16.3, "a forged reward got through"
            with pytest.raises(WorkerError, match="2 Zenoh sessions answer as this worker"):
                RemoteVecEnv("pendulum", connect=[endpoint], workers=["w1"], discovery_timeout=30).close()
        finally:
            impostor.kill()
            impostor.wait()
    finally:
        env.close()


def test_an_insiders_error_replies_do_not_fail_the_trainer(bus: tuple[Path, str], tmp_path: Path) -> None:
    """An insider answering w1's queries with errors in Zenoh's own encoding (what a timeout looks like) comes from
    another session than the pinned one: every such reply is counted foreign and the 40 steps all succeed."""
    credentials, endpoint = bus
    env = RemoteVecEnv("pendulum", connect=[endpoint], discovery_timeout=30)  # pinned to the real w1
    try:
        impostor = _impostor(tmp_path, credentials / "worker-w1.json5", endpoint, [], answers="errors")
        try:
            request = pb.StepRequest(seq=1, actions=to_tensor(np.zeros((1, 1), np.float32))).SerializeToString()

            def errors_arrive() -> bool:
                replies = env.session.get("lf/sim/pendulum/w1/step", payload=request, target=zenoh.QueryTarget.ALL)
                return any(reply.ok is None and reply.err.payload.to_bytes() == b"Timeout" for reply in replies)

            wait_until(errors_arrive, 20, "the impostor's error replies to reach the trainer")
            rewards = _rewards_of_40_steps(env)
            assert rewards.shape == (40,) and rewards.min() >= -16.3
            assert env.foreign_replies > 0, env.foreign_replies
        finally:
            impostor.kill()
            impostor.wait()
    finally:
        env.close()


def test_sessions_join_while_hundreds_of_idle_sockets_are_held_open(bus: tuple[Path, str]) -> None:
    """300 TCP sockets opened to the router by someone without credentials, never handshaking: with Zenoh's
    defaults (100 pending links, 10 s to authenticate) they keep every new session out; here sessions still join
    and find the worker, and the router closes the idle sockets after its accept timeout."""
    import contextlib
    import socket

    from linguafluid.bus.session import ACCEPT_TIMEOUT_MS

    _, endpoint = bus
    with open_session(connect=[endpoint], wait_s=30) as session:  # the router is up and w1 has joined
        wait_until(lambda: "w1" in discover_workers(session, "pendulum"), 30, "worker w1")
    host, port = endpoint.removeprefix("tcp/").rsplit(":", 1)
    idle = [socket.create_connection((host, int(port)), timeout=5) for _ in range(300)]
    try:
        joined, slowest = 0, 0.0
        for _ in range(5):
            start = time.monotonic()
            with open_session(connect=[endpoint], wait_s=10) as session:
                slowest = max(slowest, time.monotonic() - start)
                joined += "w1" in discover_workers(session, "pendulum", timeout=2.0)
        # with Zenoh's defaults the first join waits out the 10 s accept timeout of the sockets ahead of it
        assert joined == 5 and slowest < 5.0, f"{joined} joined, the slowest in {slowest:.1f} s"
        time.sleep(ACCEPT_TIMEOUT_MS / 1000 + 1.0)
        for sock in idle[:20]:  # the router has closed them: a read sees the end of the stream (or a reset)
            sock.settimeout(2.0)
            with contextlib.suppress(ConnectionResetError):
                assert sock.recv(1) == b""
    finally:
        for sock in idle:
            sock.close()


def test_the_health_role_finds_the_worker_and_the_routers_check_opens_a_real_session(
    bus: tuple[Path, str], tmp_path: Path
) -> None:
    """`linguafluid.sim.health --config health.json5`, compose's healthchecks: the worker's is healthy once w1's
    token is up, the router's once a session joins; with a wrong password the router's check fails, where a bare
    TCP connect (compose's check before) passes."""
    import socket

    credentials, endpoint = bus
    guessed = _edited(
        credentials / "health.json5",
        tmp_path / "guessed.json5",
        lambda c: c["transport"]["auth"]["usrpwd"].update(password="x"),
    )

    def health(*argv: str, config: Path = credentials / "health.json5") -> subprocess.CompletedProcess[str]:
        command = [sys.executable, "-m", "linguafluid.sim.health", *argv, "--config", str(config)]
        return subprocess.run([*command, "--connect", endpoint], capture_output=True, text=True, timeout=60)

    wait_until(lambda: health("--task", "pendulum").returncode == 0, 30, "w1 to be healthy")
    assert health("--router").returncode == 0
    refused = health("--router", config=guessed)
    assert refused.returncode == 1 and "unhealthy" in refused.stderr, refused.stderr
    host, port = endpoint.removeprefix("tcp/").rsplit(":", 1)
    socket.create_connection((host, int(port)), timeout=2).close()  # what a bare TCP check would call healthy


def test_a_trainer_pins_a_worker_by_name_and_session(bus: tuple[Path, str]) -> None:
    """`workers=["w1@<session id>"]` (a config's env.workers): the right session is used, another is refused."""
    _, endpoint = bus
    with RemoteVecEnv("pendulum", connect=[endpoint], discovery_timeout=30) as discovered:
        session_id = str(discovered._replies.repliers["w1"])
    with RemoteVecEnv("pendulum", connect=[endpoint], workers=[f"w1@{session_id}"], discovery_timeout=30) as env:
        env.reset()
        assert env.step(np.zeros((1, 1), np.float32))[0].shape == (1, 3)
    with pytest.raises(WorkerError, match="not the pinned 0123"):
        RemoteVecEnv("pendulum", connect=[endpoint], workers=["w1@0123abcd"], discovery_timeout=30)


def test_a_worker_serves_under_the_name_and_task_its_credentials_are_for(bus: tuple[Path, str]) -> None:
    """`linguafluid credentials --worker w2=pendulum` credentials: the worker takes the name w2 by itself and
    serves; asked to serve as w1, or another task, or with a role's credentials, it stops at once with the reason,
    rather than declaring keys the router drops."""
    credentials, endpoint = bus
    command = [sys.executable, "-m", "linguafluid.sim", "--envs", "1", "--connect", endpoint]
    pendulum = [*command, "--task", "pendulum"]

    def refusal(argv: list[str], config: str) -> str:
        run = subprocess.run(argv, env=_env(credentials / config), capture_output=True, text=True, timeout=60)
        assert run.returncode == 2, run.stderr
        return run.stderr.strip().splitlines()[-1]

    assert "are worker w2's" in refusal([*pendulum, "--id", "w1"], "worker-w2.json5")
    assert "of task pendulum" in refusal([*command, "--task", "burgers"], "worker-w2.json5")
    assert "--worker NAME=pendulum" in refusal(pendulum, "trainer.json5")
    worker = subprocess.Popen(pendulum, env=_env(credentials / "worker-w2.json5"), stdout=subprocess.DEVNULL)
    try:
        with RemoteVecEnv("pendulum", connect=[endpoint], workers=["w2"], discovery_timeout=30) as env:
            assert discover_workers(env.session, "pendulum") == ["w1", "w2"]
            env.reset()
            assert env.step(np.zeros((1, 1), np.float32))[0].shape == (1, 3)
    finally:
        worker.terminate()
        worker.wait(timeout=20)


# A second trainer in a process of its own: it leases nothing it can, and sends w1 resets and full-torque steps, with a
# lease and token of its own and with none, until killed; it prints the count of each error code it gets, every 20.
INTRUDER = textwrap.dedent(
    """
    import collections, json, os, sys, time
    import numpy as np
    from linguafluid.bus.session import open_session
    from linguafluid.proto import keys, linguafluid_pb2 as pb
    from linguafluid.proto.tensors import to_tensor
    from linguafluid.proto.messages import error_from_bytes

    session = open_session(connect=[sys.argv[1]], wait_s=10)
    token = session.liveliness().declare_token(keys.lease_key("intruder"))
    torque = to_tensor(np.full((1, 1), 2.0, np.float32))
    outcomes = collections.Counter()
    for i in range(10**9):
        lease = os.urandom(16) if i % 2 else b""
        if i % 3 == 0:
            request, key = pb.ResetRequest(seq=1, lease=lease, holder="intruder"), "reset"
        else:
            request, key = pb.StepRequest(seq=1, actions=torque, lease=lease), "step"
        for reply in session.get(f"lf/sim/pendulum/w1/{key}", payload=request.SerializeToString(), timeout=2):
            outcomes["served" if reply.ok is not None else error_from_bytes(reply.err.payload.to_bytes()).code] += 1
        if i % 20 == 19:
            print(json.dumps(outcomes), flush=True)
        time.sleep(0.002)
    """
)


def _trajectory(env: RemoteVecEnv, steps: int = 40) -> np.ndarray:
    """Observations of a seeded episode under a fixed sequence of actions."""
    env.seed(7)
    observations = [env.reset()]
    for i in range(steps):
        observations.append(env.step(np.full((1, 1), 1.5 * np.sin(0.3 * i), np.float32))[0])
    return np.array(observations)


def test_a_leased_worker_serves_its_trainer_only_and_the_lease_ends_with_it(
    bus: tuple[Path, str], tmp_path: Path
) -> None:
    """A second trainer's resets and steps (with a lease of its own, and with none) are refused while w1 is leased,
    so a seeded trajectory is bit-identical with and without it; the worker counts what it refused. The lease ends
    when its trainer closes (the intruder is served then), and when its trainer's process is killed."""
    credentials, endpoint = bus
    with RemoteVecEnv("pendulum", connect=[endpoint], workers=["w1"], discovery_timeout=30) as env:
        alone = _trajectory(env)
    script = tmp_path / "intruder.py"
    script.write_text(INTRUDER)
    with RemoteVecEnv("pendulum", connect=[endpoint], workers=["w1"], discovery_timeout=30) as env:
        env.reset()  # leased
        intruder = subprocess.Popen(
            [sys.executable, str(script), endpoint],
            env=_env(credentials / "trainer.json5"),
            stdout=subprocess.PIPE,
            text=True,
        )
        try:
            assert intruder.stdout is not None
            wait_until(lambda: "leased" in json.loads(intruder.stdout.readline()), 30, "the intruder to be refused")
            states = env.session.declare_subscriber(keys.state_key("pendulum", "w1"), zenoh.handlers.FifoChannel(1024))
            beside_intruder = _trajectory(env)
            refused_on_worker = max(sample_refused(states))
            outcomes = json.loads(intruder.stdout.readline())
            env.close()
            # its trainer closed: the lease is over, and the intruder (still running) is served
            wait_until(lambda: json.loads(intruder.stdout.readline()).get("served", 0) > 0, 30, "the intruder served")
        finally:
            intruder.kill()
            intruder.wait()
    np.testing.assert_array_equal(beside_intruder, alone)  # bit for bit
    assert outcomes.get("served", 0) == 0 and outcomes["leased"] > 0, outcomes
    assert refused_on_worker > 0
    # a trainer whose process dies holding the lease: its token goes with its session, and the lease with it
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLDER, endpoint],
        env=_env(credentials / "trainer.json5"),
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "leased"
        with RemoteVecEnv("pendulum", connect=[endpoint], workers=["w1"], discovery_timeout=30) as env:
            with pytest.raises(WorkerError, match="leased"):
                env.reset()
            holder.kill()
            holder.wait()
            start = time.monotonic()
            wait_until(lambda: _resets(env), 10, "the lease of a killed trainer to end")
            assert time.monotonic() - start < 5.0
    finally:
        holder.kill()
        holder.wait()


HOLDER = textwrap.dedent(
    """
    import sys, threading
    from linguafluid.trainer.vecenvs.remote import RemoteVecEnv
    env = RemoteVecEnv("pendulum", connect=[sys.argv[1]], workers=["w1"], discovery_timeout=30)
    env.reset()
    print("leased", flush=True)
    threading.Event().wait()
    """
)


def _resets(env: RemoteVecEnv) -> bool:
    try:
        env.reset()
    except WorkerError:
        return False
    return True


def sample_refused(states: Any) -> list[int]:
    """The refusals each state update on the channel reports (the worker's count, since it started)."""
    counts = [0]
    while (sample := states.try_recv()) is not None:
        update = pb.StateUpdate()
        update.ParseFromString(sample.payload.to_bytes())
        counts.append(update.refused_leased)
    return counts


def test_the_local_socket_serves_this_hosts_processes_under_the_same_access_control(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """`router --local-socket` (what `linguafluid up` runs): a worker over the socket serves a trainer over TLS and
    one over the socket alike; over the socket too, the trainer's role cannot pose as a worker, and a wrong
    password does not join. A folder other users can enter is refused at start."""
    credentials = write_credentials(tmp_path / "credentials")
    add_worker(credentials, "w1", "pendulum")
    endpoint, local = f"tcp/127.0.0.1:{free_port()}", f"unixsock-stream/{credentials / 'router.sock'}"
    router_env = {**_env(credentials / "router.json5"), "LF_ZENOH_USERS_FILE": str(credentials / "users.txt")}
    router_command = [sys.executable, "-m", "linguafluid.bus.router", "--listen", endpoint]
    open_folder = tmp_path / "open"
    open_folder.mkdir(mode=0o755)
    refused = subprocess.run(
        [*router_command, "--local-socket", str(open_folder / "router.sock")],
        env=router_env,
        capture_output=True,
        text=True,
    )
    assert refused.returncode == 2 and "must exist and be private" in refused.stderr
    router = subprocess.Popen(
        [*router_command, "--local-socket", str(credentials / "router.sock")], env=router_env, stdout=subprocess.DEVNULL
    )
    command = [sys.executable, "-m", "linguafluid.sim", "--task", "pendulum", "--envs", "1", "--connect", local]
    worker = subprocess.Popen(command, env=_env(credentials / "worker-w1.json5"), stdout=subprocess.DEVNULL)
    try:
        monkeypatch.setenv("LF_ZENOH_CONFIG", str(credentials / "trainer.json5"))
        for way in (endpoint, local):
            with RemoteVecEnv("pendulum", connect=[way], discovery_timeout=30) as env:
                rewards = _rewards_of_40_steps(env)
                assert rewards.max() <= 0.0 and rewards.min() >= -16.3, way
        impostor = _impostor(tmp_path, credentials / "trainer.json5", local, ["rogue"])
        try:
            with open_session(connect=[endpoint], wait_s=10) as session:
                assert discover_workers(session, "pendulum", timeout=2.0) == ["w1"]
        finally:
            impostor.kill()
            impostor.wait()
        guessed = _edited(
            credentials / "trainer.json5",
            tmp_path / "guessed.json5",
            lambda c: c["transport"]["auth"]["usrpwd"].update(password="x"),
        )
        assert _refused(guessed, local) and not _refused(credentials / "trainer.json5", local)
    finally:
        for process in (worker, router):
            process.terminate()
            process.wait(timeout=20)
