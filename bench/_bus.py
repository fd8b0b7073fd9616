"""A Zenoh router and its processes for a benchmark, locked as `make run` locks it: fresh credentials, the router
admitting only their certificates (mutual TLS) and passwords and enforcing each role's access control. Workers and
echoes join with credentials of their own (`router(workers={name: task})`, `role=worker_role(name)`), this process
(and its probes) as a trainer. Several may run at once (a plain-TCP one beside the TLS one, to measure what TLS
costs; another revision's router beside this tree's).

A process can run another revision's code (`bench/_revision.py`): `spawn(..., pythonpath=...)`, and so can a
router and the credentials it is given (`router(pythonpath=...)`): an older revision's bus, whole.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from linguafluid.local import free_port

_credentials: dict[str, Path] = {}  # the credentials of each router running now, by its endpoint

# Writes a bus's credentials with the code on PYTHONPATH: fresh ones in argv[1], and a worker's own for each of
# argv[2]'s {name: task} (a revision older than workers bound to tasks has one shared `worker` role instead).
_WRITE_CREDENTIALS = """
import inspect, json, sys
from pathlib import Path
from linguafluid.bus import credentials
directory = credentials.write_credentials(Path(sys.argv[1]))
if "task" in inspect.signature(credentials.add_worker).parameters:
    for name, task in json.loads(sys.argv[2]).items():
        credentials.add_worker(directory, name, task)
"""


def role_env(role: str, pythonpath: str | None = None, router: str | None = None) -> dict[str, str]:
    """The environment of a process of `role` (worker, trainer) on a running router's bus (`router`, by its
    endpoint; default: the one started last), one thread."""
    if not _credentials:
        raise RuntimeError("no bench router is running: use `with router():`")
    credentials = _credentials[router] if router else list(_credentials.values())[-1]
    env = {**os.environ, "LF_ZENOH_CONFIG": str(credentials / f"{role}.json5"), "LF_ZENOH_USERS_FILE": ""}
    env["OMP_NUM_THREADS"] = "1"
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    return env


def worker_role(name: str, router: str | None = None) -> str:
    """The role a worker `name` joins a running router's bus with (`router`: as in role_env): its own credentials,
    or an older revision's shared worker role."""
    credentials = _credentials[router] if router else list(_credentials.values())[-1]
    return f"worker-{name}" if (credentials / f"worker-{name}.json5").is_file() else "worker"


def spawn(
    *argv: str,
    stdout: int = subprocess.DEVNULL,
    role: str = "trainer",
    pythonpath: str | None = None,
    router: str | None = None,
) -> subprocess.Popen[bytes]:
    """`python *argv` on a bench bus (`router`: as in role_env) in `role` (a worker's: `worker_role`), one thread."""
    return subprocess.Popen(
        [sys.executable, *argv], env=role_env(role, pythonpath, router), stdout=stdout, stderr=subprocess.DEVNULL
    )


@contextmanager
def router(
    *,
    tls: bool = True,
    workers: dict[str, str] | None = None,
    pythonpath: str | None = None,
    guard: bool = False,
    local_socket: bool = False,
) -> Iterator[tuple[str, list[subprocess.Popen[bytes]]]]:
    """(its endpoint, the processes to stop with it): a locked router on a free loopback port, over mutual TLS as
    `make run`'s, or (`tls=False`) over plain TCP with the same passwords and access control, with credentials for
    `workers` ({name: task}), all of `pythonpath`'s code where given, behind its guard (HAProxy) with `guard`;
    with `local_socket`, also on a unix socket in its credentials folder, and the endpoint given is that socket's
    (as `linguafluid up` runs it). This process's own sessions join as a trainer of the router started last.
    Whatever is appended to the list is terminated on the way out."""
    # named tls/ outright: an older revision's sessions (--against) take the endpoint as is
    endpoint = f"{'tls' if tls else 'tcp'}/127.0.0.1:{free_port()}"
    with tempfile.TemporaryDirectory() as scratch:
        credentials = Path(scratch) / "credentials"
        code = {"PYTHONPATH": pythonpath} if pythonpath else {}
        subprocess.run(
            [sys.executable, "-c", _WRITE_CREDENTIALS, str(credentials), json.dumps(workers or {})],
            env={**os.environ, **code},
            check=True,
        )
        if not tls:
            _strip_tls(credentials)
        _credentials[endpoint] = credentials
        extra = ["--guard"] if guard else []
        given = endpoint
        if local_socket:
            extra += ["--local-socket", str(credentials / "router.sock")]
            given = f"unixsock-stream/{credentials / 'router.sock'}"
            _credentials[given] = credentials
        saved = {name: os.environ.get(name) for name in ("LF_ZENOH_CONFIG", "LF_ZENOH_USERS_FILE")}
        router_env = {
            **os.environ,
            "LF_ZENOH_CONFIG": str(credentials / "router.json5") if tls else "",
            "LF_ZENOH_USERS_FILE": str(credentials / "users.txt"),
            **code,
        }
        processes = [
            subprocess.Popen(
                [sys.executable, "-m", "linguafluid.bus.router", "--listen", endpoint, *extra],
                env=router_env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        ]
        os.environ.update({"LF_ZENOH_CONFIG": str(credentials / "trainer.json5"), "LF_ZENOH_USERS_FILE": ""})
        time.sleep(1.0)
        try:
            yield given, processes
        finally:
            for process in processes:
                process.terminate()
                process.wait(timeout=20)
            _credentials.pop(endpoint)
            _credentials.pop(given, None)
            for name, value in saved.items():
                if value is None:
                    os.environ.pop(name, None)
                else:
                    os.environ[name] = value


def _strip_tls(credentials: Path) -> None:
    """The session files without their certificates: passwords only, over plain TCP."""
    for path in credentials.glob("*.json5"):
        if path.name == "router.json5":
            continue
        config = json.loads(path.read_text())
        del config["transport"]["link"]
        path.write_text(json.dumps(config))
