"""The stack's supervisor (`linguafluid.stack`): restarts, healthchecks, secrets, and docker-compose.yml's topology
run natively with `linguafluid up`, locked, trained through, a worker killed, the embedder scaled."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from linguafluid.compose import port_shifted, replica_urls
from linguafluid.local import free_port
from linguafluid.stack import (
    Child,
    Stack,
    StackError,
    load_services,
    should_restart,
)

from tests.conftest import answers_200, wait_until
from tests.test_compose import COMPOSE, ROOT


def test_restart_policies() -> None:
    assert should_restart("always", 0, 99) and should_restart("unless-stopped", 1, 0)
    assert should_restart("on-failure", 1, 50) and not should_restart("on-failure", 0, 0)
    assert should_restart("on-failure:2", 1, 1) and not should_restart("on-failure:2", 1, 2)
    assert not should_restart("no", 1, 0)


def test_a_hung_healthcheck_counts_as_a_failed_probe(tmp_path: Path) -> None:
    """A service whose probe hangs past its timeout fails its healthcheck (as compose counts it), and what waits
    for it to be healthy never starts."""
    compose = tmp_path / "compose.yml"
    healthcheck = {"test": ["CMD-SHELL", "sleep 30"], "interval": "0.1s", "timeout": "0.3s", "retries": 2}
    slow = {"command": ["python", "-c", "import time; time.sleep(60)"], "healthcheck": healthcheck}
    waiter = {"command": ["python", "-c", "print('started')"], "depends_on": {"slow": {"condition": "service_healthy"}}}
    compose.write_text(yaml.safe_dump({"services": {"slow": slow, "waiter": waiter}}))
    started = time.monotonic()
    with pytest.raises(StackError, match="slow failed its healthcheck 2 times"):
        Stack(compose).up([])
    assert time.monotonic() - started < 10


def test_on_failure_restarts_up_to_its_limit_without_blocking_the_others(tmp_path: Path, capsys) -> None:
    compose = tmp_path / "compose.yml"
    compose.write_text(
        yaml.safe_dump(
            {
                "services": {
                    "flaky": {"command": ["python", "-c", "import sys; sys.exit(3)"], "restart": "on-failure:2"},
                    "ticker": {
                        "command": [
                            "python",
                            "-c",
                            "import time\nfor i in range(30): print('tick', flush=True); time.sleep(0.1)",
                        ]
                    },
                }
            }
        )
    )
    started = time.monotonic()
    assert Stack(compose).up([]) == 0
    out = capsys.readouterr().out
    assert out.count("restarting in") == 2 and "flaky exited with code 3" in out
    assert out.count("tick") >= 25  # the ticker kept running (and being relayed) through flaky's back-off
    assert time.monotonic() - started < 20


def test_secrets_map_to_their_files_natively(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    compose = tmp_path / "compose.yml"
    script = "import os, pathlib; print('read', pathlib.Path(os.environ['TOKEN_FILE']).read_text())"
    reader = {"command": ["python", "-c", script], "environment": {"TOKEN_FILE": "/run/secrets/token"}}
    raw = {"services": {"reader": {**reader, "secrets": ["token"]}}, "secrets": {"token": {"file": "token.txt"}}}
    compose.write_text(yaml.safe_dump(raw))
    with pytest.raises(StackError, match=r"secret file .*token\.txt does not exist"):
        Stack(compose).up([])
    (tmp_path / "token.txt").write_text("s3cret")
    assert Stack(compose).up([]) == 0
    assert "read s3cret" in capsys.readouterr().out
    raw["services"]["reader"]["secrets"] = ["unknown"]
    compose.write_text(yaml.safe_dump(raw))
    with pytest.raises(StackError, match="uses secret 'unknown'"):
        load_services(compose, environ={})


def stack_env(tmp_path: Path, **extra: str) -> dict[str, str]:
    return {
        **os.environ,
        "LF_CREDENTIALS_DIR": str(tmp_path / "credentials"),  # `up` writes them there
        "LF_EMBEDDER_PORT": str(free_port()),
        "LF_ZENOH_PORT": str(free_port()),
        "LF_EMBEDDER_MODELS": "all-MiniLM-L6-v2",
        "LF_EMBEDDER_COMPILE": "false",
        "LF_EMBEDDER_CACHE_DIR": str(tmp_path / "cache"),
        "LF_RUNS_DIR": str(tmp_path / "runs"),
        **extra,
    }


def test_native_stack_trains_and_evaluates(tmp_path: Path) -> None:
    env = stack_env(tmp_path, LF_TIMESTEPS="512", LF_EVAL_EPISODES="2")
    command = [sys.executable, "-m", "linguafluid.cli", "up", "--exit-code-from", "trainer"]
    result = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-2000:]
    (run,) = (tmp_path / "runs").iterdir()
    evaluation = json.loads((run / "eval.json").read_text())
    assert evaluation["task"] == "pendulum" and evaluation["reward"] == "semantic" and evaluation["episodes"] == 2
    assert not json.loads((run / "run.json").read_text())["local"]  # trained on the Zenoh worker
    for service in ("zenoh-router", "embedder", "sim-pendulum", "trainer"):
        assert f"\n{service}" in result.stdout, f"no log lines of {service}"
    assert "| pendulum | semantic |" in result.stdout
    # beside it, the committed physical runs the compose file names (LF_BASELINE_RUNS), read as run folders
    assert "for comparison, physical-reward PPO on pendulum, in docs/results (3 seeds" in result.stdout


def test_up_trains_a_registration_of_the_users_own_with_a_template_that_reads_the_action(tmp_path: Path) -> None:
    """A class entry point without render(), registered by a module the worker and the trainer import
    (env.imports, LF_ENV_IMPORT), over the locked bus; its template reads the action."""
    config = tmp_path / "drift.yaml"
    config.write_text(
        "goal: The point is at the origin and the push is gentle\n"
        "template:\n"
        "  format: 'The point is {x:.1f} from the origin and the push is {push:.1f}'\n"
        "  quantities: {x: 'abs(obs[0])', push: 'abs(action[0])'}\n"
        "env: {id: Toy/ClassEntry-v0, imports: [tests.sim.toy_envs], n_envs: 1}\n"
    )
    env = stack_env(tmp_path, LF_TIMESTEPS="256", LF_EVAL_EPISODES="2")
    command = [sys.executable, "-m", "linguafluid.cli", "up", "--config", str(config), "--exit-code-from", "trainer"]
    result = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-2000:]
    (run,) = (tmp_path / "runs").iterdir()
    evaluation = json.loads((run / "eval.json").read_text())
    assert evaluation["reward"] == "semantic" and evaluation["episodes"] == 2
    assert set(evaluation["baselines"]) == {"zero", "random"}
    assert not json.loads((run / "run.json").read_text())["local"]  # trained on the Zenoh worker
    assert "\nsim-gym" in result.stdout and "no frame for this env" in result.stdout
    assert "Traceback" not in result.stdout + result.stderr


def test_the_native_stack_is_locked(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """`linguafluid up`'s embedder answers 401 without the key it wrote and 200 with it; its router refuses a
    session without a password and admits the trainer role's; its dashboard asks for its own key."""
    import httpx
    from linguafluid.bus.session import open_session

    env = stack_env(tmp_path, LF_DASHBOARD_PORT=str(free_port()))
    command = [sys.executable, "-m", "linguafluid.cli", "up", "embedder", "dashboard"]
    up = subprocess.Popen(command, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    embedder = f"http://127.0.0.1:{env['LF_EMBEDDER_PORT']}"
    dashboard = f"http://127.0.0.1:{env['LF_DASHBOARD_PORT']}"
    router = f"tcp/127.0.0.1:{env['LF_ZENOH_PORT']}"
    credentials = tmp_path / "credentials"
    try:
        wait_until(lambda: answers_200(f"{embedder}/ready"), 180, "the stack's embedder")
        body = {"goal": "The pendulum is upright", "descriptions": ["The pendulum is hanging down"]}
        assert httpx.post(f"{embedder}/reward", json=body, timeout=30).status_code == 401
        key = {"Authorization": f"Bearer {(credentials / 'embedder.key').read_text().strip()}"}
        assert httpx.post(f"{embedder}/reward", json=body, headers=key, timeout=30).status_code == 200
        assert httpx.get(f"{dashboard}/api/state", timeout=5).status_code == 401
        dashboard_key = {"Authorization": f"Bearer {(credentials / 'dashboard.key').read_text().strip()}"}
        assert httpx.get(f"{dashboard}/api/state", headers=dashboard_key, timeout=5).status_code == 200
        monkeypatch.setenv("LF_ZENOH_CONFIG", "")  # no password
        with pytest.raises(ConnectionError):
            open_session(connect=[router], wait_s=3).close()
        monkeypatch.setenv("LF_ZENOH_CONFIG", str(credentials / "trainer.json5"))
        open_session(connect=[router], wait_s=10).close()
    finally:
        up.send_signal(signal.SIGTERM)
        up.wait(timeout=60)


def test_a_killed_worker_is_reported_and_restarted(tmp_path: Path) -> None:
    command = [sys.executable, "-m", "linguafluid.cli", "up", "sim-pendulum", "--scale", "sim-pendulum=2"]
    up = subprocess.Popen(command, cwd=ROOT, env=stack_env(tmp_path), stdout=subprocess.PIPE, text=True)
    assert up.stdout is not None
    lines: list[str] = []
    try:
        pid = None
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            lines.append(up.stdout.readline())
            if match := re.search(r"started sim-pendulum-2 \(pid (\d+)\)", lines[-1]):
                pid = int(match.group(1))
            if pid and "serving" in lines[-1] and lines[-1].startswith("sim-pendulum-2"):
                break
        assert pid, "".join(lines)
        # a worker of its own, named after its replica (its credentials allow only that name's keys of pendulum)
        assert "worker sim-pendulum-2 serving" in lines[-1], lines[-1]
        users = (tmp_path / "credentials" / "users.txt").read_text()
        assert "\nworker-sim-pendulum-2@pendulum:" in users and "\nworker:" not in users
        os.kill(pid, signal.SIGKILL)
        while time.monotonic() < deadline:
            lines.append(up.stdout.readline())
            if "sim-pendulum-2 exited with code -9; restarting" in lines[-1]:
                break
        else:
            pytest.fail("the death was not reported:\n" + "".join(lines))
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and "worker sim-pendulum-2 serving" not in lines[-1]:
            lines.append(up.stdout.readline())
        assert "worker sim-pendulum-2 serving" in lines[-1], "not back under its name:\n" + "".join(lines[-20:])
    finally:
        up.send_signal(signal.SIGTERM)
        rest, _ = up.communicate(timeout=60)
    assert up.returncode == 130
    assert "stopping" in rest


def test_a_scaled_service_gets_a_port_per_replica_and_its_clients_every_url(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Natively, `--scale embedder=2` runs replica k on the published port + k (as compose publishes replicas on
    a host port range) and probes each; the trainer's LF_EMBEDDER_URL lists both, so its client fails over."""
    from linguafluid.bus.credentials import write_credentials

    monkeypatch.setenv("LF_CREDENTIALS_DIR", str(write_credentials(tmp_path / "credentials")))
    for variable in ("LF_EMBEDDER_PORT", "LF_ZENOH_PORT"):
        monkeypatch.delenv(variable, raising=False)
    stack = Stack(COMPOSE, scale={"embedder": 2})
    names = list(stack.services)
    scaled = stack.scaled()
    assert scaled == {"embedder": (2, [8100])} and stack.replica_labels("embedder") == ["embedder-1", "embedder-2"]
    replicas = [Child(f"embedder-{i + 1}", stack.services["embedder"], names, ROOT, 10, index=i) for i in (0, 1)]
    assert [child.env["LF_EMBEDDER_PORT"] for child in replicas] == ["8100", "8101"]
    trainer = Child("trainer", stack.services["trainer"], names, ROOT, 10, scaled=scaled)
    assert trainer.env["LF_EMBEDDER_URL"] == "http://127.0.0.1:8100,http://127.0.0.1:8101"
    assert replica_urls("tls/zenoh-router:7447", scaled) == "tls/zenoh-router:7447"  # not scaled: as written
    assert port_shifted("urlopen('http://localhost:8100/ready')", [8100], 1) == "urlopen('http://localhost:8101/ready')"
    assert port_shifted("18100 8100.5 8100", [8100], 1) == "18100 8100.5 8101"  # the port alone, not digits in others


def test_up_scale_embedder_runs_two_replicas(tmp_path: Path) -> None:
    env = stack_env(tmp_path)
    port = int(env["LF_EMBEDDER_PORT"])
    command = [sys.executable, "-m", "linguafluid.cli", "up", "embedder", "--scale", "embedder=2"]
    up = subprocess.Popen(command, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for replica in (port, port + 1):
            wait_until(lambda replica=replica: answers_200(f"http://127.0.0.1:{replica}/ready"), 240, f"{replica}")
    finally:
        up.send_signal(signal.SIGTERM)
        up.wait(timeout=60)
