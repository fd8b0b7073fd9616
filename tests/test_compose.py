"""docker-compose.yml and its native reading (`linguafluid.compose`): the files are valid and consistent with the
code, interpolation, environment entries and service selection follow compose."""

from __future__ import annotations

import importlib.util
import json
import os
import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest
import yaml
from linguafluid.bus.credentials import compose_workers
from linguafluid.compose import StackError, interpolate, load_services, parse_environment, select, to_loopback
from linguafluid.stack import served_task

ROOT = Path(__file__).resolve().parents[1]
COMPOSE = ROOT / "docker-compose.yml"
CREDENTIALS = {"LF_CREDENTIALS_DIR": "/credentials"}  # what docker-compose.yml requires to be read at all
EXTRAS = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"])


def test_compose_files_are_valid() -> None:
    compose = shutil.which("docker-compose")
    assert compose, "docker-compose (Debian's package) validates the file; `make setup` installs it"
    env = {**os.environ, **CREDENTIALS}
    for override in (None, "docker-compose.gpu.yml", "docker-compose.multihost.yml"):
        arguments = ["-f", "docker-compose.yml", *(["-f", override] if override else [])]
        result = subprocess.run(
            [compose, *arguments, "config", "-q"], cwd=ROOT, env=env, capture_output=True, text=True
        )
        assert result.returncode == 0, result.stderr
    env.pop("LF_CREDENTIALS_DIR")
    result = subprocess.run([compose, "config", "-q"], cwd=ROOT, env=env, capture_output=True, text=True)
    assert result.returncode != 0 and "run linguafluid credentials" in result.stderr


def test_compose_publishes_loopback_only_checks_every_service_and_keeps_secrets_off_command_lines() -> None:
    raw = yaml.safe_load(COMPOSE.read_text())
    services = load_services(COMPOSE, environ=CREDENTIALS)
    for name, service in raw["services"].items():
        for port in service.get("ports", []):
            assert port.startswith("127.0.0.1:"), f"{name} publishes {port} beyond this machine"
        if name != "trainer":  # the one job: it runs to its end, and nothing waits on it
            assert services[name].healthcheck, f"{name} has no healthcheck"
        assert not any("key" in part.lower() or "password" in part.lower() for part in services[name].command)
    assert "ports" not in raw["services"]["zenoh-router"], "Zenoh is not published unless asked (multihost file)"
    assert set(services["trainer"].depends_on.values()) == {"service_healthy"}
    assert services["embedder"].environment["LF_EMBEDDER_API_KEY_FILE"] == "/run/secrets/embedder-key"
    assert services["zenoh-router"].secrets == {
        "/run/secrets/zenoh-users": "/credentials/users.txt",
        "/run/secrets/zenoh-router": "/credentials/router.json5",
        "/run/secrets/zenoh-health": "/credentials/health.json5",
    }
    roles = {name: service.environment.get("LF_ZENOH_CONFIG") for name, service in services.items()}
    assert roles["zenoh-router"] == "/run/secrets/zenoh-router"
    assert roles["trainer"] == "/run/secrets/zenoh-trainer" and roles["dashboard"] == "/run/secrets/zenoh-observer"
    health = ["--config", "/run/secrets/zenoh-health"]
    assert " ".join(health) in " ".join(services["zenoh-router"].healthcheck), "the router's: a real session"
    workers = {
        name: service for name, service in services.items() if python_module(service.command) == "linguafluid.sim"
    }
    assert set(workers) == set(compose_workers()), "every worker service has credentials of its own, and only they"
    for name, service in workers.items():  # each its own file, bound to the task its command serves
        assert service.secrets[roles[name]] == f"/credentials/worker-{name}.json5", name
        assert served_task(service.command) == compose_workers()[name], name
        assert " ".join(health) in " ".join(service.healthcheck), f"{name}: its healthcheck cannot declare a worker"
    pinned = services["trainer"].environment["LF_WORKERS"].split(",")
    assert {f"{task}/{name}" for name, task in compose_workers().items() if name != "sim-gym"} == set(pinned)
    # the bus is TLS: every endpoint the file names (router, workers, trainer, dashboard) says so
    endpoints = re.findall(r"\b[a-z]+/(?:zenoh-router|0\.0\.0\.0):\$\{LF_ZENOH_PORT", COMPOSE.read_text())
    assert len(endpoints) == 4 and all(endpoint.startswith("tls/") for endpoint in endpoints), endpoints


def python_module(command: list[str]) -> str | None:
    return command[2] if command[:2] == ["python", "-m"] else None


def test_every_service_command_and_image_exists() -> None:
    raw = yaml.safe_load(COMPOSE.read_text())
    for name, service in load_services(COMPOSE, environ=CREDENTIALS).items():
        module = python_module(service.command)
        if module:
            assert importlib.util.find_spec(module), f"{name}: no module {module}"
        else:
            assert service.command[0] == "tensorboard", name
        dockerfile = ROOT / raw["services"][name]["build"]["dockerfile"]
        assert dockerfile.exists(), f"{name}: {dockerfile} is missing"


@pytest.mark.parametrize("dockerfile", sorted(ROOT.glob("services/*/Dockerfile")), ids=lambda p: p.parent.name)
def test_dockerfiles_install_an_extra_that_exists_and_run_as_non_root(dockerfile: Path) -> None:
    text = dockerfile.read_text()
    extras = re.findall(r"pip install --no-deps '\.\[(\w+)\]'", text)
    assert extras and set(extras) <= EXTRAS, (extras, EXTRAS)
    assert extras == [dockerfile.parent.name], "each image installs its own service's extra only"
    lock = f"locks/{dockerfile.parent.name}.txt"
    assert f"COPY {lock} /tmp/lock.txt" in text and "pip install --require-hashes -r /tmp/lock.txt" in text, (
        "its dependencies come from its lock, hash-checked"
    )
    assert re.search(r"^USER (?!root)\w+", text, re.MULTILINE), "images run as a non-root user"
    command = json.loads(re.search(r"^CMD (\[.*\])$", text, re.MULTILINE).group(1))
    assert importlib.util.find_spec(python_module(command) or "")


def _requirement_names(requirements: list[str]) -> set[str]:
    return {re.split(r"[\s<>=!~\[;]", r, maxsplit=1)[0].lower().replace("_", "-") for r in requirements}


@pytest.mark.parametrize("extra", ["dev", "embedder", "sim", "trainer", "dashboard"])
def test_each_lock_pins_every_dependency_of_its_extra_with_hashes(extra: str) -> None:
    """locks/<extra>.txt (`make lock`): what `make setup` (dev) and each image install with --require-hashes."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    wanted, todo = _requirement_names(project["dependencies"]), [extra]
    while todo:  # extras that include other extras: linguafluid[sim]
        for requirement in project["optional-dependencies"][todo.pop()]:
            if requirement.startswith("linguafluid["):
                todo += requirement[len("linguafluid[") : -1].split(",")
            else:
                wanted |= _requirement_names([requirement])
    text = (ROOT / "locks" / f"{extra}.txt").read_text()
    pins = dict(re.findall(r"^([a-z0-9][a-z0-9._-]*)==(\S+) \\\n\s+--hash=sha256:[0-9a-f]{64}", text, re.MULTILINE))
    pinned = {name.replace("_", "-") for name in pins}
    assert wanted - {"torch"} <= pinned, sorted(wanted - pinned)
    assert "torch" not in pinned and not any(name.startswith("nvidia-") for name in pinned)  # the CPU build, apart


def test_interpolation_and_loopback_mapping() -> None:
    environ = {"SET": "x", "EMPTY": ""}
    tree = {"a": "${SET}-${MISSING:-d}-${EMPTY:-e}-${EMPTY-f}-$$-$SET-${SET:?no}-${EMPTY?no}", "b": ["${SET}"]}
    assert interpolate(tree, environ) == {"a": "x-d-e--$-x-x-", "b": ["x"]}
    for required in ("${MISSING:?run this first}", "${EMPTY:?run this first}", "${MISSING?run this first}"):
        with pytest.raises(StackError, match="is required: run this first"):
            interpolate(required, environ)
    names = ["embedder", "zenoh-router"]
    assert to_loopback("http://embedder:8100", names) == "http://127.0.0.1:8100"
    assert to_loopback("tcp/zenoh-router:7447", names) == "tcp/127.0.0.1:7447"
    assert to_loopback("tcp/0.0.0.0:7447", names) == "tcp/127.0.0.1:7447"
    assert to_loopback("0.0.0.0", names) == "127.0.0.1"
    assert to_loopback("configs/embedder.yaml", names) == "configs/embedder.yaml"
    # a bare service name is a program or an argument, never a host: `tensorboard`, `linguafluid embedder`
    assert to_loopback("tensorboard", [*names, "tensorboard"]) == "tensorboard"
    assert to_loopback("embedder", names) == "embedder"


def test_the_tools_profile_keeps_its_program(tmp_path: Path) -> None:
    from linguafluid.stack import Child

    services = load_services(COMPOSE, environ=CREDENTIALS)
    child = Child("tensorboard", services["tensorboard"], list(services), tmp_path, 10)
    assert Path(child.argv[0]).name == "tensorboard" and "127.0.0.1" in child.argv  # --host 0.0.0.0 mapped


def test_environment_entries_follow_compose() -> None:
    environ = {"PASSED": "from the host"}
    listed = ["A=1", "B=x=y", "PASSED", "ABSENT", "EMPTY="]
    assert parse_environment(listed, "s", environ) == {"A": "1", "B": "x=y", "PASSED": "from the host", "EMPTY": ""}
    mapping = {"FLAG": True, "OFF": False, "N": 3, "PASSED": None, "ABSENT": None}
    assert parse_environment(mapping, "s", environ) == {
        "FLAG": "true",
        "OFF": "false",
        "N": "3",
        "PASSED": "from the host",
    }
    for bad in (["=x"], [3], {"NESTED": {"a": 1}}, "A=1"):
        with pytest.raises(StackError, match="environment"):
            parse_environment(bad, "s", environ)


def test_selection_follows_dependencies_and_profiles() -> None:
    services = load_services(COMPOSE, environ=CREDENTIALS)
    order = select(services, [], [])
    assert order.index("zenoh-router") < order.index("sim-pendulum") < order.index("trainer")
    assert order.index("embedder") < order.index("trainer")
    assert "tensorboard" not in order and "sim-burgers" not in order
    assert "tensorboard" in select(services, [], ["tools"])
    assert "sim-cylinder" not in order and "sim-cylinder" in select(services, [], ["cylinder"])
    assert select(services, ["sim-pendulum"], []) == ["zenoh-router", "sim-pendulum"]
