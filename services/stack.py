"""`linguafluid up`: the services of docker-compose.yml, run natively as child processes.

The compose file stays the one description of the topology. Natively, each service's `command` runs with its
`environment`; service host names (and 0.0.0.0) in commands and environment map to 127.0.0.1, ports stay as
written; `depends_on` conditions are honoured (service_started, service_healthy through the service's own
healthcheck, service_completed_successfully); `restart` policies restart a child that dies; logs are prefixed per
service; SIGINT/SIGTERM stop every child and wait for it.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

_VARIABLE = re.compile(r"\$(?:\$|\{([A-Za-z_][A-Za-z0-9_]*)(?:(:?-)([^}]*))?\}|([A-Za-z_][A-Za-z0-9_]*))")
_DURATION = re.compile(r"^(?:(\d+(?:\.\d+)?)m)?(?:(\d+(?:\.\d+)?)s)?$")


class StackError(RuntimeError):
    pass


def interpolate(value: Any, environ: dict[str, str]) -> Any:
    """Compose-style ${VAR}, ${VAR:-default}, ${VAR-default}, $VAR and $$ in every string of a YAML tree."""
    if isinstance(value, str):

        def substitute(match: re.Match[str]) -> str:
            if match.group(0) == "$$":
                return "$"
            name = match.group(1) or match.group(4)
            operator, default = match.group(2), match.group(3) or ""
            current = environ.get(name)
            if operator == ":-" and not current:
                return default
            if operator == "-" and current is None:
                return default
            return current or ""

        return _VARIABLE.sub(substitute, value)
    if isinstance(value, list):
        return [interpolate(item, environ) for item in value]
    if isinstance(value, dict):
        return {key: interpolate(item, environ) for key, item in value.items()}
    return value


def parse_duration(text: str | int | float | None, default: float) -> float:
    if text is None:
        return default
    if isinstance(text, int | float):
        return float(text)
    match = _DURATION.match(text.strip())
    if not match or not any(match.groups()):
        raise StackError(f"cannot read duration {text!r} (use e.g. 5s, 1m30s)")
    minutes, seconds = (float(g) if g else 0.0 for g in match.groups())
    return minutes * 60 + seconds


@dataclass
class Service:
    name: str
    command: list[str]
    environment: dict[str, str]
    depends_on: dict[str, str]
    healthcheck: list[str] | None = None
    health_interval: float = 5.0
    health_retries: int = 3
    health_start_period: float = 0.0
    restart: str = "no"
    profiles: list[str] = field(default_factory=list)


def _as_command(value: Any, name: str) -> list[str]:
    if isinstance(value, str):
        return shlex.split(value)
    if isinstance(value, list) and value:
        return [str(part) for part in value]
    raise StackError(f"service {name!r} has no command to run natively")


def load_services(path: Path, environ: dict[str, str] | None = None) -> dict[str, Service]:
    raw = yaml.safe_load(path.read_text())
    if not isinstance(raw, dict) or not isinstance(raw.get("services"), dict):
        raise StackError(f"{path} has no services")
    tree = interpolate(raw, dict(os.environ if environ is None else environ))
    services = {}
    for name, spec in tree["services"].items():
        environment = spec.get("environment") or {}
        if isinstance(environment, list):
            environment = dict(item.split("=", 1) for item in environment)
        depends = spec.get("depends_on") or {}
        if isinstance(depends, list):
            depends = {dep: "service_started" for dep in depends}
        else:
            depends = {dep: (cond or {}).get("condition", "service_started") for dep, cond in depends.items()}
        health = spec.get("healthcheck") or {}
        test = health.get("test")
        if isinstance(test, str):
            test = ["CMD-SHELL", test]
        services[name] = Service(
            name=name,
            command=_as_command(spec.get("command"), name),
            environment={key: str(value) for key, value in environment.items()},
            depends_on=depends,
            healthcheck=None if not test or test[0] == "NONE" else list(test),
            health_interval=parse_duration(health.get("interval"), 5.0),
            health_retries=int(health.get("retries", 3)),
            health_start_period=parse_duration(health.get("start_period"), 0.0),
            restart=str(spec.get("restart", "no")),
            profiles=list(spec.get("profiles") or []),
        )
    for service in services.values():
        for dependency in service.depends_on:
            if dependency not in services:
                raise StackError(f"service {service.name!r} depends on unknown service {dependency!r}")
    return services


def select(services: dict[str, Service], wanted: list[str], profiles: list[str]) -> list[str]:
    """Names to start, dependencies first: the wanted ones (default: all in active profiles) and what they need."""
    for name in wanted:
        if name not in services:
            raise StackError(f"no service {name!r}; services: {', '.join(services)}")
    roots = wanted or [n for n, s in services.items() if not s.profiles or set(s.profiles) & set(profiles)]
    order: list[str] = []
    visiting: set[str] = set()

    def visit(name: str) -> None:
        if name in order:
            return
        if name in visiting:
            raise StackError(f"dependency cycle through {name!r}")
        visiting.add(name)
        for dependency in services[name].depends_on:
            visit(dependency)
        visiting.discard(name)
        order.append(name)

    for name in roots:
        visit(name)
    return order


def to_loopback(text: str, hostnames: list[str]) -> str:
    """Service host names and 0.0.0.0, before a port or as a whole value, become 127.0.0.1."""
    pattern = r"(?<![\w.-])(" + "|".join(re.escape(h) for h in [*hostnames, "0.0.0.0"]) + r")(?=:\d|$)"
    return re.sub(pattern, "127.0.0.1", text)


def resolve_executable(program: str) -> str:
    if program in ("python", "python3"):
        return sys.executable
    beside_python = Path(sys.executable).parent / program
    if beside_python.exists():
        return str(beside_python)
    return shutil.which(program) or program


class Child:
    """One running replica of a service, its output relayed line by line with a prefix."""

    def __init__(self, label: str, service: Service, hostnames: list[str], cwd: Path, width: int) -> None:
        self.label = label
        self.service = service
        self.argv = [to_loopback(arg, hostnames) for arg in service.command]
        self.argv[0] = resolve_executable(self.argv[0])
        self.env = {**os.environ, **{k: to_loopback(v, hostnames) for k, v in service.environment.items()}}
        self.env["PYTHONUNBUFFERED"] = "1"
        self.cwd = cwd
        self.prefix = f"{label:<{width}} | "
        self.restarts = 0
        self.reported = False  # its exit has been announced and it will not be restarted
        self.process: subprocess.Popen[bytes] | None = None

    def start(self) -> None:
        self.process = subprocess.Popen(
            self.argv, cwd=self.cwd, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT
        )
        threading.Thread(target=self._relay, args=(self.process,), daemon=True).start()

    def _relay(self, process: subprocess.Popen[bytes]) -> None:
        assert process.stdout is not None
        for line in iter(process.stdout.readline, b""):
            sys.stdout.write(self.prefix + line.decode(errors="replace"))
            sys.stdout.flush()

    def poll(self) -> int | None:
        return None if self.process is None else self.process.poll()

    def stop(self) -> None:
        if self.process is not None and self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)


class Stack:
    def __init__(self, compose_file: Path, *, scale: dict[str, int] | None = None, profiles: list[str] | None = None):
        self.compose_file = compose_file
        self.cwd = compose_file.resolve().parent
        self.services = load_services(compose_file)
        self.scale = scale or {}
        self.profiles = profiles or []
        self.children: list[Child] = []
        self._stopping = threading.Event()

    def log(self, message: str) -> None:
        print(f"linguafluid up: {message}", flush=True)

    def up(self, wanted: list[str], *, exit_code_from: str | None = None, abort_on_exit: bool = False) -> int:
        order = select(self.services, wanted, self.profiles)
        if exit_code_from and exit_code_from not in order:
            raise StackError(f"--exit-code-from {exit_code_from}: that service is not started")
        hostnames = list(self.services)
        width = max(len(n) for n in order) + 3
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: self._stopping.set())
        try:
            for name in order:
                self._wait_for_dependencies(self.services[name])
                if self._stopping.is_set():
                    break
                for replica in range(1, self.scale.get(name, 1) + 1):
                    label = name if self.scale.get(name, 1) == 1 else f"{name}-{replica}"
                    child = Child(label, self.services[name], hostnames, self.cwd, width)
                    child.start()
                    self.children.append(child)
                    self.log(f"started {label} (pid {child.process.pid if child.process else '?'})")
            return self._supervise(exit_code_from, abort_on_exit)
        finally:
            self.down()

    def _wait_for_dependencies(self, service: Service) -> None:
        for dependency, condition in service.depends_on.items():
            replicas = [c for c in self.children if c.service.name == dependency]
            if condition == "service_healthy":
                self._wait_healthy(self.services[dependency], replicas)
            elif condition == "service_completed_successfully":
                for child in replicas:
                    while (code := child.poll()) is None and not self._stopping.is_set():
                        time.sleep(0.2)
                    if code not in (0, None):
                        raise StackError(f"{child.label} exited with {code}; {service.name} needs it to succeed")

    def _wait_healthy(self, service: Service, replicas: list[Child]) -> None:
        if service.healthcheck is None:
            raise StackError(f"{service.name} has no healthcheck, but a dependency waits for it to be healthy")
        kind, *test = service.healthcheck
        argv = ["sh", "-c", test[0]] if kind == "CMD-SHELL" else [resolve_executable(test[0]), *test[1:]]
        hostnames = list(self.services)
        argv = [to_loopback(arg, hostnames) for arg in argv]
        self.log(f"waiting for {service.name} to be healthy")
        started = time.monotonic()
        failures = 0
        while not self._stopping.is_set():
            for child in replicas:
                if child.poll() is not None:
                    raise StackError(f"{child.label} exited with {child.poll()} before it became healthy")
            probe = subprocess.run(argv, cwd=self.cwd, capture_output=True, timeout=60)
            if probe.returncode == 0:
                self.log(f"{service.name} is healthy ({time.monotonic() - started:.0f} s)")
                return
            if time.monotonic() - started > service.health_start_period:
                failures += 1
                if failures >= service.health_retries:
                    raise StackError(f"{service.name} failed its healthcheck {failures} times")
            self._stopping.wait(service.health_interval)

    def _supervise(self, exit_code_from: str | None, abort_on_exit: bool) -> int:
        while not self._stopping.is_set():
            for child in self.children:
                code = child.poll()
                if code is None:
                    continue
                name = child.service.name
                if exit_code_from == name:
                    self.log(f"{child.label} exited with code {code}; stopping the stack")
                    return code
                restart = child.service.restart
                if restart in ("always", "unless-stopped") or (restart == "on-failure" and code != 0):
                    child.restarts += 1
                    self.log(f"{child.label} exited with code {code}; restarting (restart #{child.restarts})")
                    time.sleep(min(child.restarts, 5))
                    child.start()
                    continue
                if not child.reported:
                    self.log(f"{child.label} exited with code {code}")
                    child.reported = True
                    if abort_on_exit:
                        return code
            if self.children and all(child.reported for child in self.children):
                self.log("every service has exited")
                return 0
            self._stopping.wait(0.2)
        self.log("stopping")
        return 130

    def down(self, grace: float = 15.0) -> None:
        for child in reversed(self.children):
            child.stop()
        deadline = time.monotonic() + grace
        for child in reversed(self.children):
            if child.process is None:
                continue
            try:
                child.process.wait(timeout=max(deadline - time.monotonic(), 0.1))
            except subprocess.TimeoutExpired:
                self.log(f"{child.label} did not stop in {grace:.0f} s; killing it")
                child.process.kill()
                child.process.wait()
