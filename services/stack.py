"""`linguafluid up`: the services of docker-compose.yml, run natively as child processes.

The compose file stays the one description of the topology. Natively, each service's `command` runs with its
`environment`; service host names (and 0.0.0.0) in commands and environment map to 127.0.0.1, ports stay as
written; a service's `secrets` (compose mounts them at /run/secrets/<name>) map to their files on this host;
`depends_on` conditions are honoured (service_started, service_healthy through the service's own healthcheck, run
with the service's environment, service_completed_successfully); `restart` policies restart a child that dies; logs
are prefixed per service; SIGINT/SIGTERM stop every child and wait for it. This module is the supervisor; reading
the file (interpolation, services, the host's view of a container's) is `linguafluid.compose`.
"""

from __future__ import annotations

import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from linguafluid.bus.credentials import LOCAL_SOCKET
from linguafluid.compose import (  # the compose model; these names also stay importable from here
    SECRETS_DIR,
    Scaled,
    Service,
    StackError,
    flag_values,
    interpolate,
    load_services,
    native,
    native_environment,
    parse_duration,
    parse_environment,
    parse_secrets,
    select,
    to_host_paths,
    to_loopback,
)

__all__ = [
    "SECRETS_DIR",
    "Child",
    "Service",
    "Stack",
    "StackError",
    "interpolate",
    "load_services",
    "native",
    "native_environment",
    "parse_duration",
    "parse_environment",
    "parse_secrets",
    "resolve_executable",
    "select",
    "should_restart",
    "to_host_paths",
    "to_loopback",
]


def should_restart(policy: str, code: int, restarts: int) -> bool:
    """Compose's restart policies: no, always, unless-stopped, on-failure[:max-retries]."""
    kind, _, limit = policy.partition(":")
    if kind in ("always", "unless-stopped"):
        return True
    if kind == "on-failure" and code != 0:
        return not limit or restarts < int(limit)
    return False


def served_task(command: list[str]) -> str:
    """The task a worker's command (`python -m linguafluid.sim --task T | --env-id ID [--import M]`) serves."""
    from linguafluid.sim.tasks import task_for

    try:
        return task_for(
            next(iter(flag_values(command, "--task")), None),
            next(iter(flag_values(command, "--env-id")), None),
            flag_values(command, "--import"),
        ).name
    except ValueError as error:
        raise StackError(f"worker command {' '.join(command)}: {error}") from None


def resolve_executable(program: str) -> str:
    if program in ("python", "python3"):
        return sys.executable
    beside_python = Path(sys.executable).parent / program
    if beside_python.exists():
        return str(beside_python)
    return shutil.which(program) or program


class Child:
    """One running replica of a service, its output relayed line by line with a prefix."""

    def __init__(
        self,
        label: str,
        service: Service,
        hostnames: list[str],
        cwd: Path,
        width: int,
        *,
        index: int = 0,
        scaled: Scaled | None = None,
    ) -> None:
        self.label = label
        self.service = service
        self.index = index  # among its service's replicas: natively it listens on its published ports + index
        program, *arguments = service.command
        mapped = (native(arg, service, hostnames, shift=index, scaled=scaled) for arg in arguments)
        self.argv = [resolve_executable(program), *mapped]
        self.env = native_environment(service, hostnames, shift=index, scaled=scaled)
        self.env["PYTHONUNBUFFERED"] = "1"
        self.cwd = cwd
        self.prefix = f"{label:<{width}} | "
        self.restarts = 0
        self.restart_at: float | None = None  # when a scheduled restart is due (monotonic clock)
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
        own_workers = self._workers_of_their_own(order, hostnames)
        scaled = self.scaled()
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: self._stopping.set())
        try:
            for name in order:
                self._wait_for_dependencies(self.services[name])
                if self._stopping.is_set():
                    break
                for index, label in enumerate(self.replica_labels(name)):
                    child = Child(label, self.services[name], hostnames, self.cwd, width, index=index, scaled=scaled)
                    if label in own_workers:
                        child.env["LF_ZENOH_CONFIG"] = str(own_workers[label][1])
                    elif own_workers:  # a trainer uses exactly the workers started here (linguafluid.settings)
                        child.env["LF_WORKERS"] = ",".join(
                            f"{task}/{worker}" for worker, (task, _) in own_workers.items()
                        )
                    self._on_the_local_socket(child, hostnames)
                    child.start()
                    self.children.append(child)
                    self.log(f"started {label} (pid {child.process.pid if child.process else '?'})")
            return self._supervise(exit_code_from, abort_on_exit)
        finally:
            self.down()

    def scaled(self) -> Scaled:
        """The services scaled past one replica that publish ports: natively, each replica gets its own."""
        return {
            name: (count, self.services[name].ports)
            for name, count in self.scale.items()
            if count > 1 and name in self.services and self.services[name].ports
        }

    def replica_labels(self, name: str) -> list[str]:
        """The replicas' names: the service's alone, or <service>-1 ... <service>-N when scaled."""
        count = self.scale.get(name, 1)
        return [name] if count == 1 else [f"{name}-{replica}" for replica in range(1, count + 1)]

    def _workers_of_their_own(self, order: list[str], hostnames: list[str]) -> dict[str, tuple[str, Path]]:
        """replica -> (its task, its credentials): each replica of a service that joins the bus with a worker's
        credentials (worker-<service>.json5) gets its own, named after the replica (`sim-pendulum`, or
        `sim-pendulum-2` when scaled) and bound to the task its command serves: the router, started after this,
        allows each only its own keys of that task. (Compose mounts one file for every replica of a service.)"""
        from linguafluid.bus.credentials import WORKER_USER, add_worker

        own: dict[str, tuple[str, Path]] = {}
        for name in order:
            service = self.services[name]
            config = Path(native(service.environment.get("LF_ZENOH_CONFIG", ""), service, hostnames))
            if not config.name.startswith(WORKER_USER) or not config.parent.is_dir():
                continue
            task = served_task(service.command)
            for label in self.replica_labels(name):
                own[label] = (task, add_worker(config.parent, label, task))
        return own

    def _on_the_local_socket(self, child: Child, hostnames: list[str]) -> None:
        """Natively every process is on this host: the router also listens on a unix socket in the credentials
        folder (0700: no other user reaches it), and the workers and the trainer connect there, past the guard's
        hop and TLS (`linguafluid.bus.router --local-socket`). Containers cannot share it; the healthchecks and the
        dashboard (which names its endpoint on its command line) keep the router's port."""
        router = next((s for s in self.services.values() if "LF_ZENOH_USERS_FILE" in s.environment), None)
        if router is None:
            return
        folder = Path(native(router.environment["LF_ZENOH_USERS_FILE"], router, hostnames)).parent
        socket_path = folder / LOCAL_SOCKET
        if child.service is router:
            child.env["LF_ZENOH_LOCAL_SOCKET"] = str(socket_path)
        elif "LF_ZENOH_CONNECT" in child.service.environment:
            child.env["LF_ZENOH_CONNECT"] = f"unixsock-stream/{socket_path}"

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
        """Until every replica passes the service's healthcheck (each probed as compose would, inside its own
        container: with its environment and, natively, its own ports)."""
        if service.healthcheck is None:
            raise StackError(f"{service.name} has no healthcheck, but a dependency waits for it to be healthy")
        kind, *test = service.healthcheck
        hostnames = list(self.services)
        self.log(f"waiting for {service.name} to be healthy")
        started = time.monotonic()
        failures = 0
        pending = {child.label: child for child in replicas}
        while not self._stopping.is_set():
            for child in list(pending.values()):
                if child.poll() is not None:
                    raise StackError(f"{child.label} exited with {child.poll()} before it became healthy")
                argv = ["sh", "-c", test[0]] if kind == "CMD-SHELL" else [resolve_executable(test[0]), *test[1:]]
                argv = [native(arg, service, hostnames, shift=child.index) for arg in argv]
                env = native_environment(service, hostnames, shift=child.index)
                try:
                    healthy = subprocess.run(
                        argv, cwd=self.cwd, env=env, capture_output=True, timeout=service.health_timeout
                    )
                    passed = healthy.returncode == 0
                except subprocess.TimeoutExpired:  # a hung probe is a failed probe, as compose counts it
                    passed = False
                if passed:
                    del pending[child.label]
            if not pending:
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
                if code is None or child.reported:
                    continue
                name = child.service.name
                if exit_code_from == name:
                    self.log(f"{child.label} exited with code {code}; stopping the stack")
                    return code
                if child.restart_at is not None:  # waiting out its back-off, without blocking the others
                    if time.monotonic() >= child.restart_at:
                        child.restart_at = None
                        child.start()
                    continue
                if should_restart(child.service.restart, code, child.restarts):
                    child.restarts += 1
                    delay = min(child.restarts, 5)
                    self.log(f"{child.label} exited with code {code}; restarting in {delay} s (#{child.restarts})")
                    child.restart_at = time.monotonic() + delay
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
