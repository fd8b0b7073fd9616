"""docker-compose.yml read as `linguafluid up` runs it: compose's variable interpolation, services (command,
environment, secrets, dependencies, restart policy, healthcheck, profiles, scale), and how a container's view maps
to this host's (service host names and 0.0.0.0 to 127.0.0.1, /run/secrets/<name> to the secret's file). The
supervisor that runs them is `linguafluid.stack`."""

from __future__ import annotations

import os
import re
import shlex
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

_VARIABLE = re.compile(r"\$(?:\$|\{([A-Za-z_][A-Za-z0-9_]*)(?:(:?[-?])([^}]*))?\}|([A-Za-z_][A-Za-z0-9_]*))")
_DURATION = re.compile(r"^(?:(\d+(?:\.\d+)?)m)?(?:(\d+(?:\.\d+)?)s)?$")


class StackError(RuntimeError):
    pass


def interpolate(value: Any, environ: dict[str, str]) -> Any:
    """Compose-style ${VAR}, ${VAR:-default}, ${VAR-default}, $VAR and $$ in every string of a YAML tree, and the
    required ${VAR:?message} (unset or empty) and ${VAR?message} (unset): a StackError with the message."""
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
            if (operator == ":?" and not current) or (operator == "?" and current is None):
                raise StackError(f"{name} is required: {default or 'it is not set'}")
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
    health_timeout: float = 30.0
    health_retries: int = 3
    health_start_period: float = 0.0
    restart: str = "no"
    profiles: list[str] = field(default_factory=list)
    secrets: dict[str, str] = field(default_factory=dict)  # where compose mounts a secret -> its file here
    ports: list[int] = field(default_factory=list)  # the container ports it publishes


# Natively, replica k (from 0) of a scaled service listens on each port it publishes plus k, as compose publishes
# replicas on a host port range ("127.0.0.1:8100-8101:8100"); the others reach every replica (`replica_urls`).
Scaled = dict[str, tuple[int, list[int]]]  # a service scaled past one replica -> (replicas, its container ports)


SECRETS_DIR = "/run/secrets"


def parse_secrets(value: Any, service: str, files: dict[str, Path]) -> dict[str, str]:
    """A service's `secrets` (names, or {source, target}) as mount path -> file, from the top-level `secrets`."""
    mounts = {}
    for entry in value or []:
        source, target = (entry, entry) if isinstance(entry, str) else (entry.get("source"), entry.get("target"))
        if source not in files:
            raise StackError(f"service {service!r} uses secret {source!r}, which the top-level secrets lack")
        target = target or source
        mounts[target if target.startswith("/") else f"{SECRETS_DIR}/{target}"] = str(files[source])
    return mounts


def to_host_paths(text: str, mounts: dict[str, str]) -> str:
    for mounted, path in mounts.items():
        text = text.replace(mounted, path)
    return text


def _as_command(value: Any, name: str) -> list[str]:
    if isinstance(value, str):
        return shlex.split(value)
    if isinstance(value, list) and value:
        return [str(part) for part in value]
    raise StackError(f"service {name!r} has no command to run natively")


def _scalar(value: Any) -> str:
    """A YAML scalar as compose passes it on: true/false in lower case, numbers as written."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def parse_environment(value: Any, service: str, environ: dict[str, str]) -> dict[str, str]:
    """Compose's `environment`, as a mapping or a list of `KEY=VALUE`. A bare `KEY` (list) or `KEY:` with no value
    (mapping) passes the variable through from the environment `up` runs in, and is left out where that lacks it."""
    if value is None:
        return {}
    if isinstance(value, list):
        pairs: dict[str, Any] = {}
        for item in value:
            if not isinstance(item, str) or not item or item.startswith("="):
                raise StackError(f"service {service!r}: environment entry {item!r} is not KEY=VALUE or KEY")
            key, sep, text = item.partition("=")
            pairs[key] = text if sep else None
        value = pairs
    if not isinstance(value, dict):
        raise StackError(f"service {service!r}: environment must be a mapping or a list, not {type(value).__name__}")
    result = {}
    for key, item in value.items():
        if item is None:
            if key in environ:
                result[str(key)] = environ[key]
        elif isinstance(item, dict | list):
            raise StackError(f"service {service!r}: environment {key} must be a single value, not {item!r}")
        else:
            result[str(key)] = _scalar(item)
    return result


def load_services(path: Path, environ: dict[str, str] | None = None) -> dict[str, Service]:
    raw = yaml.safe_load(path.read_text())
    if not isinstance(raw, dict) or not isinstance(raw.get("services"), dict):
        raise StackError(f"{path} has no services")
    environ = dict(os.environ if environ is None else environ)
    tree = interpolate(raw, environ)
    secret_files = {
        name: (path.parent / str((spec or {}).get("file", ""))).resolve()
        for name, spec in (tree.get("secrets") or {}).items()
    }
    services = {}
    for name, spec in tree["services"].items():
        environment = parse_environment(spec.get("environment"), name, environ)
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
            environment=environment,
            depends_on=depends,
            healthcheck=None if not test or test[0] == "NONE" else list(test),
            health_interval=parse_duration(health.get("interval"), 5.0),
            health_timeout=parse_duration(health.get("timeout"), 30.0),
            health_retries=int(health.get("retries", 3)),
            health_start_period=parse_duration(health.get("start_period"), 0.0),
            restart=_restart_policy(spec.get("restart", "no"), name),
            profiles=list(spec.get("profiles") or []),
            secrets=parse_secrets(spec.get("secrets"), name, secret_files),
            ports=[_container_port(entry, name) for entry in spec.get("ports") or []],
        )
    for service in services.values():
        for dependency in service.depends_on:
            if dependency not in services:
                raise StackError(f"service {service.name!r} depends on unknown service {dependency!r}")
    return services


def flag_values(command: list[str], flag: str) -> list[str]:
    """The values a command gives `flag` (`--import A --import B` -> [A, B]), in order."""
    return [command[i + 1] for i, arg in enumerate(command[:-1]) if arg == flag]


def worker_of(services: dict[str, Service], task: str | None) -> Service:
    """The compose file's worker of `task`, the service whose command runs `linguafluid.sim --task <task>`; for
    None (a Gymnasium id that is none of ours), the generic worker (`--env-id`)."""
    for service in services.values():
        command = service.command or []
        if "linguafluid.sim" not in command:
            continue
        if (flag_values(command, "--task") == [task]) if task is not None else flag_values(command, "--env-id"):
            return service
    wanted = f"`--task {task}`" if task is not None else "`--env-id` (the generic worker)"
    raise StackError(f"no service runs linguafluid.sim with {wanted}")


def _container_port(entry: Any, service: str) -> int:
    """The container side of a `ports` entry: "127.0.0.1:8100-8101:8100", "8100:8100/tcp", {target: 8100}."""
    text = str(entry.get("target", "")) if isinstance(entry, dict) else str(entry)
    port = text.rsplit(":", 1)[-1].split("/")[0]
    if not port.isdigit():
        raise StackError(f"service {service!r}: ports entry {entry!r} has no single container port")
    return int(port)


def _restart_policy(value: Any, service: str) -> str:
    policy = "no" if value is False else str(value)
    kind, sep, limit = policy.partition(":")
    if kind not in ("no", "always", "unless-stopped", "on-failure") or (
        sep and (kind != "on-failure" or not limit.isdigit())
    ):
        raise StackError(f"service {service!r}: restart {policy!r} is not no, always, unless-stopped or on-failure[:N]")
    return policy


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
    """Service host names before a port (`embedder:8100`, `tcp/zenoh-router:7447`) and 0.0.0.0 (before a port or
    as a whole value) become 127.0.0.1. A bare service name is left alone: it may be a program or an argument
    (`tensorboard`, `linguafluid embedder`), and a host without a port is not how this file names one."""
    hosts = r"(?<![\w.-])(" + "|".join(re.escape(h) for h in [*hostnames, "0.0.0.0"]) + r")(?=:\d)"
    return "127.0.0.1" if text == "0.0.0.0" else re.sub(hosts, "127.0.0.1", text)


def port_shifted(text: str, ports: list[int], shift: int) -> str:
    """A replica's own values with each port its service publishes moved up by `shift` (its index)."""
    if not shift or not ports:
        return text
    pattern = r"(?<![\w.])(" + "|".join(str(port) for port in ports) + r")(?![\w.])"
    return re.sub(pattern, lambda match: str(int(match.group(1)) + shift), text)


def replica_urls(text: str, scaled: Scaled) -> str:
    """A value that names one scaled service by host and published port (`http://embedder:8100`) names each of
    its replicas instead, comma-separated (`http://embedder:8100,http://embedder:8101`): clients that take
    several URLs (LF_EMBEDDER_URL) fail over between them."""
    for name, (count, ports) in scaled.items():
        match = re.fullmatch(rf"(.*(?<![\w.-]){re.escape(name)}:)({'|'.join(map(str, ports))})(\b.*)", text)
        if match:
            head, port, tail = match.group(1), int(match.group(2)), match.group(3)
            return ",".join(f"{head}{port + index}{tail}" for index in range(count))
    return text


def native(text: str, service: Service, hostnames: list[str], *, shift: int = 0, scaled: Scaled | None = None) -> str:
    """A command argument or environment value as it reads outside a container: hosts and secrets mapped, and for
    replica `shift` of a scaled service its ports (`port_shifted`), and other scaled services' replicas listed."""
    text = port_shifted(replica_urls(text, scaled or {}), service.ports, shift)
    return to_host_paths(to_loopback(text, hostnames), service.secrets)


def native_environment(
    service: Service, hostnames: list[str], *, shift: int = 0, scaled: Scaled | None = None
) -> dict[str, str]:
    """This process's environment with the service's own on top, mapped (a child's, and its healthcheck's)."""
    missing = [path for path in service.secrets.values() if not Path(path).is_file()]
    if missing:
        raise StackError(f"service {service.name!r}: secret file {missing[0]} does not exist")
    mapped = {k: native(v, service, hostnames, shift=shift, scaled=scaled) for k, v in service.environment.items()}
    return {**os.environ, **mapped}
