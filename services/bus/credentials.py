"""Zenoh credentials for a LinguaFluid bus: who may join, and over what (what each role may do there:
`linguafluid.bus.access`).

`write_credentials(directory)` makes, with a fresh random password per role and a fresh certificate authority:

    users.txt        the router's user:password dictionary (Zenoh's usrpwd authentication)
    router.json5     the router's TLS: its server certificate, and the CA that client certificates must chain to
    trainer.json5    trainers: query workers, watch their tokens (lf/sim/**), publish progress (lf/train/**)
    observer.json5   dashboards and `watch`: subscribe and watch tokens, nothing else
    health.json5     healthchecks: join, and ask whether a worker's token is up; nothing else (it cannot declare)
    ca.pem, ca.key   the bus's certificate authority (ca.key only ever signs more certificates here)
    embedder.key     an API key for the embedder (LF_EMBEDDER_API_KEY_FILE)
    dashboard.key    the dashboard's key (LF_DASHBOARD_API_KEY_FILE): a browser opens /?key=<it> once

and `add_worker(directory, name, task)` (`linguafluid credentials --worker NAME=TASK`) a worker's own credentials,
worker-NAME.json5: user `worker-NAME@TASK`, whose declarations the router allows only on that worker's keys of that
task (lf/sim/TASK/NAME/**), so one worker cannot answer, or be discovered, as another worker or under another task.
There is no shared worker role: every worker process holds credentials for its one name (`linguafluid credentials`
writes them for docker-compose.yml's workers; `linguafluid up` for each replica it starts).

Each role's file holds its password, its client certificate and key, and the CA, inline: every session the
project opens reads the Zenoh config file named by `LF_ZENOH_CONFIG` (`transport.zenoh_config`), so a process gets
its role, and mutual TLS, by that one variable (`linguafluid.bus.session` speaks `tls/` where a config carries a
certificate). A router given the dictionary (`LF_ZENOH_USERS_FILE`) admits only sessions with a password from it,
and enforces `linguafluid.bus.access.access_control()`, deny by default: a trainer or a dashboard cannot declare a
worker's token or answer a worker's queries, so it cannot pose as a worker. Files are written 0600 in a 0700
directory.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import secrets
import shlex
from pathlib import Path
from typing import Any

from linguafluid.private_files import write_private
from linguafluid.proto import keys

log = logging.getLogger("linguafluid.bus")

ROLES = ("trainer", "observer", "health")
KEYS = ("embedder.key", "dashboard.key")
PASSWORD_FILES = ("users.txt", *(f"{role}.json5" for role in ROLES))
AUTHORITY_FILES = ("ca.pem", "ca.key")
WORKER_USER = "worker-"  # a worker's user name: worker-<its name>@<its task>
LOCAL = "@local"  # a user's subject over the router's local socket: <user>@local
LOCAL_SOCKET = "router.sock"  # the router's local socket, in the credentials folder (`router --local-socket`)
GENERIC_WORKER = ("sim-gym", "CartPole-v1")  # docker-compose.yml's worker of any Gymnasium id, and its default id


def compose_workers() -> dict[str, str]:
    """docker-compose.yml's workers, each service with the task its credentials are for: `sim-<task>` for each task
    we ship (tests/test_compose.py holds the file to it), and the generic sim-gym, whose task follows LF_ENV_ID
    (default CartPole-v1: another id needs `--worker sim-gym=<its task>`)."""
    from linguafluid.sim.tasks import SHIPPED  # here, not at import: the router's and dashboard's images need no sim

    return {**{f"sim-{name}": name for name in SHIPPED}, GENERIC_WORKER[0]: GENERIC_WORKER[1]}


def credential_files() -> tuple[str, ...]:
    """Every file `linguafluid credentials` writes into its folder."""
    return (
        *PASSWORD_FILES,
        "router.json5",
        *AUTHORITY_FILES,
        *KEYS,
        *(f"worker-{name}.json5" for name in compose_workers()),
    )


def write_credentials(directory: Path) -> Path:
    """Fresh credentials in `directory` (made 0700 if new); any already there are replaced. Returns it."""
    directory = Path(directory).resolve()
    directory.mkdir(parents=True, exist_ok=True)
    directory.chmod(0o700)
    _write_users(directory, {role: secrets.token_urlsafe(24) for role in ROLES})
    _write_authority(directory)
    for name in KEYS:
        write_private(directory / name, secrets.token_urlsafe(32))
    _add_compose_workers(directory)
    return directory


def ensure_credentials(directory: Path) -> Path:
    """The credentials in `directory`: all written afresh where users.txt or a role's file is missing. What an older
    release did not write is added and the passwords stay: a role (health), a key, the CA and certificates (the role
    files gain their TLS section), docker-compose.yml's workers. What it wrote that bound no worker to a task (the
    shared `worker` user, worker-NAME users of any task) is removed, with a warning naming each."""
    directory = Path(directory)
    users_file = directory / "users.txt"
    # (every release wrote these two; health.json5 is new, and added below)
    if not users_file.is_file() or not all((directory / f"{role}.json5").is_file() for role in ("trainer", "observer")):
        return write_credentials(directory)
    users = read_users(users_file)
    unbound = [user for user in users if user not in ROLES and worker_identity(user) is None]
    for user in unbound:
        log.warning("removed %s: it binds no worker to a task (linguafluid credentials --worker NAME=TASK)", user)
        del users[user]
        (directory / f"{user}.json5").unlink(missing_ok=True)
    added = [role for role in ROLES if role not in users or not (directory / f"{role}.json5").is_file()]
    users.update({role: secrets.token_urlsafe(24) for role in added})
    if unbound or added:
        _write_users(directory, users)
    if not all((directory / name).is_file() for name in ("router.json5", *AUTHORITY_FILES)):
        _write_authority(directory)
    else:
        for role in added:
            _write_session_config(directory, role, users[role], _read_authority(directory))
    for name in KEYS:
        if not (directory / name).is_file():
            write_private(directory / name, secrets.token_urlsafe(32))
    _add_compose_workers(directory)
    return directory.resolve()


def add_worker(directory: Path, name: str, task: str) -> Path:
    """worker-<name>.json5 in `directory` (whose credentials it ensures): worker `name`'s own password and client
    certificate, for `task` only; its user joins users.txt, which a router reads when it starts. Written again, it
    gets a fresh password (and the task given, which replaces the earlier one). Returns the file."""
    return _add_worker(ensure_credentials(directory), name, task)


def _add_worker(directory: Path, name: str, task: str) -> Path:
    user = worker_user(name, task)
    users = {
        other: password
        for other, password in read_users(directory / "users.txt").items()
        if not _same_worker(other, name)
    }
    users[user] = secrets.token_urlsafe(24)
    _write_users(directory, users)
    return _write_session_config(directory, user, users[user], _read_authority(directory))


def _same_worker(user: str, name: str) -> bool:
    identity = worker_identity(user)
    return identity is not None and identity[1] == name


def _add_compose_workers(directory: Path) -> None:
    """docker-compose.yml's workers, each its own credentials, where they are not written yet."""
    for name, task in compose_workers().items():
        if not (directory / f"worker-{name}.json5").is_file():
            _add_worker(directory, name, task)


def worker_user(name: str, task: str) -> str:
    """The user name of worker `name` of `task` (both single key chunks: '@' is in neither)."""
    return f"{WORKER_USER}{keys.check_name('worker', name)}@{keys.check_name('task', task)}"


def config_file(user: str) -> str:
    """The file a user's session config is written to: worker-<name>.json5 for a worker, <user>.json5 for a role."""
    identity = worker_identity(user)
    return f"{WORKER_USER}{identity[1]}.json5" if identity else f"{user}.json5"


def worker_identity(user: str | None) -> tuple[str, str] | None:
    """(task, worker name) that a worker's user is for, or None for any other user."""
    if not user or not user.startswith(WORKER_USER) or "@" not in user:
        return None
    name, _, task = user.removeprefix(WORKER_USER).partition("@")
    try:
        return keys.check_name("task", task), keys.check_name("worker", name)
    except ValueError:
        return None


def parse_worker_binding(binding: str) -> tuple[str, str]:
    """(name, task) from `--worker NAME=TASK`; a ValueError of one line for anything else (a bare NAME included)."""
    name, separator, task = binding.partition("=")
    if not separator:
        raise ValueError(
            f"--worker {binding}: a worker is bound to its task now; give --worker {binding}=TASK (e.g. "
            f"--worker {binding}={GENERIC_WORKER[1]}; a Gymnasium id's task is its id, with '/' as '.')"
        )
    keys.check_name("worker", name)
    keys.check_name("task", task)
    return name, task


def _write_users(directory: Path, passwords: dict[str, str]) -> None:
    write_private(directory / "users.txt", "".join(f"{user}:{password}\n" for user, password in passwords.items()))


def read_users(users_file: Path) -> dict[str, str]:
    users = {}
    for line in users_file.read_text().splitlines():
        user, separator, password = line.partition(":")
        if separator and user:
            users[user] = password
    return users


def _write_authority(directory: Path) -> None:
    """A fresh CA, the router's certificate and a client certificate in every session config, for the passwords in
    users.txt."""
    # imported here: only writing credentials needs `cryptography`, not every process that reads them
    from linguafluid.bus import certificates

    authority = certificates.new_authority()
    write_private(directory / "ca.key", authority.key.decode())
    write_private(directory / "ca.pem", authority.certificate.decode())
    write_router_certificate(directory)
    for user, password in read_users(directory / "users.txt").items():
        _write_session_config(directory, user, password, authority)


def write_router_certificate(directory: Path, router_hosts: list[str] | None = None) -> None:
    """router.json5: a server certificate from the directory's CA for this host's names, the compose service's and
    `router_hosts` (certificates.router_names), and the CA that client certificates must chain to."""
    from linguafluid.bus import certificates

    authority = _read_authority(directory)
    router = certificates.issue(authority, "zenoh-router", server_names=certificates.router_names(router_hosts))
    tls = certificates.tls_section(authority.certificate, router, server=True)
    write_private(directory / "router.json5", json.dumps({"transport": {"link": {"tls": tls}}}, indent=2))


def _read_authority(directory: Path) -> Any:
    from linguafluid.bus import certificates

    return certificates.Pair((directory / "ca.key").read_bytes(), (directory / "ca.pem").read_bytes())


def _write_session_config(directory: Path, user: str, password: str, authority: Any) -> Path:
    """The user's file (`config_file`): its password, and a client certificate for it (common name: the user)."""
    from linguafluid.bus import certificates

    tls = certificates.tls_section(authority.certificate, certificates.issue(authority, user), server=False)
    config = {"transport": {"auth": {"usrpwd": {"user": user, "password": password}}, "link": {"tls": tls}}}
    path = directory / config_file(user)
    write_private(path, json.dumps(config, indent=2))
    return path


def default_directory() -> Path:
    """`LF_CREDENTIALS_DIR`, else ~/.config/linguafluid/credentials."""
    return Path(os.environ.get("LF_CREDENTIALS_DIR") or Path.home() / ".config" / "linguafluid" / "credentials")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="linguafluid credentials",
        description="Write the stack's Zenoh passwords, access roles, certificates and keys (once), and print the "
        'LF_CREDENTIALS_DIR that docker-compose.yml reads: eval "$(linguafluid credentials)" && docker compose up',
    )
    parser.add_argument(
        "--dir", type=Path, default=None, help="default: $LF_CREDENTIALS_DIR or ~/.config/linguafluid/credentials"
    )
    parser.add_argument("--renew", action="store_true", help="replace existing credentials with fresh ones")
    parser.add_argument(
        "--worker",
        action="append",
        default=[],
        metavar="NAME=TASK",
        help="also write worker-NAME.json5: worker NAME's own credentials, allowed only its own keys of TASK "
        "(restart the router)",
    )
    parser.add_argument(
        "--router-host",
        action="append",
        default=[],
        metavar="NAME",
        help="a name or address other hosts reach the router by: its certificate is issued again to include it",
    )
    args = parser.parse_args(argv)
    try:  # before anything is written
        bindings = [parse_worker_binding(binding) for binding in args.worker]
    except ValueError as error:
        parser.error(str(error))
    logging.basicConfig(level=logging.WARNING, format="# %(levelname)s: %(message)s")  # stderr, beside the export
    directory = args.dir or default_directory()
    directory = write_credentials(directory) if args.renew else ensure_credentials(directory)
    if args.router_host:
        write_router_certificate(directory, args.router_host)
    for name, task in bindings:
        print(f"# wrote {add_worker(directory, name, task)} (worker {name} of task {task})", flush=True)
    print(f"export LF_CREDENTIALS_DIR={shlex.quote(str(directory))}")


if __name__ == "__main__":
    main()
