"""Zenoh credentials and access control for a LinguaFluid bus: who may join, over what, and what each role may do.

`write_credentials(directory)` makes, with a fresh random password per role and a fresh certificate authority:

    users.txt        the router's user:password dictionary (Zenoh's usrpwd authentication)
    router.json5     the router's TLS: its server certificate, and the CA that client certificates must chain to
    worker.json5     sim workers: answer queries, publish states and frames, declare worker tokens (lf/sim/**)
    trainer.json5    trainers: query workers, watch their tokens (lf/sim/**), publish progress (lf/train/**)
    observer.json5   dashboards and `watch`: subscribe and watch tokens, nothing else
    ca.pem, ca.key   the bus's certificate authority (ca.key only ever signs more certificates here)
    embedder.key     an API key for the embedder (LF_EMBEDDER_API_KEY_FILE)
    dashboard.key    the dashboard's key (LF_DASHBOARD_API_KEY_FILE): a browser opens /?key=<it> once

and `add_worker(directory, name)` (`linguafluid credentials --worker NAME`) a worker of its own, worker-NAME.json5:
user `worker-NAME`, whose declarations the router allows only on that worker's keys (lf/sim/<task>/NAME/**), so
one worker host cannot answer, or be discovered, as another.

Each role's file holds its password, its client certificate and key, and the CA, inline: every session the
project opens reads the Zenoh config file named by `LF_ZENOH_CONFIG` (`transport.zenoh_config`), so a process gets
its role, and mutual TLS, by that one variable (`linguafluid.bus.session` speaks `tls/` where a config carries a
certificate). A router given the dictionary (`LF_ZENOH_USERS_FILE`) admits only sessions with a password from it,
and enforces `access_control()`, deny by default: a trainer or a dashboard cannot declare a worker's token or
answer a worker's queries, so it cannot pose as a worker. Files are written 0600 in a 0700 directory.
"""

from __future__ import annotations

import argparse
import json
import os
import secrets
import shlex
from pathlib import Path
from typing import Any

from linguafluid.private_files import write_private
from linguafluid.proto import keys

ROLES = ("worker", "trainer", "observer")
KEYS = ("embedder.key", "dashboard.key")
PASSWORD_FILES = ("users.txt", *(f"{role}.json5" for role in ROLES))
AUTHORITY_FILES = ("ca.pem", "ca.key")
FILES = (*PASSWORD_FILES, "router.json5", *AUTHORITY_FILES, *KEYS)
NAMED_WORKER = "worker-"  # the user name of a worker of its own: worker-<its name>

# (role, flow) -> what the router lets that role's sessions send (ingress) and receive (egress), and where.
_SIM, _TRAIN, _ALL = ["lf/sim/**"], ["lf/train/**"], ["lf/**"]
_WORKER_EGRESS = [(["query", "declare_subscriber", "liveliness_token"], _SIM)]
_RULES: dict[tuple[str, str], list[tuple[list[str], list[str]]]] = {
    # (liveliness_query: a worker's healthcheck asks whether its token is up)
    ("worker", "ingress"): [(["declare_queryable", "reply", "put", "liveliness_token", "liveliness_query"], _SIM)],
    ("worker", "egress"): _WORKER_EGRESS,
    ("trainer", "ingress"): [
        (["query", "declare_liveliness_subscriber", "liveliness_query", "declare_subscriber"], _SIM),
        (["put"], _TRAIN),
    ],
    # declarations a session receives tell its queriers and publishers that someone answers or listens
    ("trainer", "egress"): [
        (["reply", "liveliness_token", "put", "declare_queryable"], _SIM),
        (["declare_subscriber"], _TRAIN),
    ],
    ("observer", "ingress"): [(["declare_subscriber", "declare_liveliness_subscriber", "liveliness_query"], _ALL)],
    ("observer", "egress"): [(["put", "liveliness_token"], _ALL)],
}


def _named_worker_rules(name: str) -> dict[tuple[str, str], list[tuple[list[str], list[str]]]]:
    """A worker of its own: what it sends (answers, states, its token) only on its own keys, under any task; what
    it hears, and whom it may ask whether a token is up (its healthcheck), as any worker."""
    own = [f"{keys.ROOT}/*/{name}", f"{keys.ROOT}/*/{name}/**"]
    return {
        (NAMED_WORKER + name, "ingress"): [
            (["declare_queryable", "reply", "put", "liveliness_token"], own),
            (["liveliness_query"], _SIM),
        ],
        (NAMED_WORKER + name, "egress"): _WORKER_EGRESS,
    }


def access_control(named_workers: list[str] | tuple[str, ...] = ()) -> dict[str, Any]:
    """Zenoh's `access_control` section: deny by default, each role allowed what `_RULES` lists, and each worker
    of its own (user worker-<name>) what `_named_worker_rules` does."""
    grants_by_subject = dict(_RULES)
    for name in named_workers:
        grants_by_subject.update(_named_worker_rules(name))
    rules, policies = [], []
    for (subject, flow), grants in grants_by_subject.items():
        for i, (messages, key_exprs) in enumerate(grants):
            rule_id = f"{subject}-{flow}-{i}"
            rules.append(
                {
                    "id": rule_id,
                    "messages": messages,
                    "flows": [flow],
                    "permission": "allow",
                    "key_exprs": key_exprs,
                }
            )
            policies.append({"rules": [rule_id], "subjects": [subject]})
    users = [*ROLES, *(NAMED_WORKER + name for name in named_workers)]
    return {
        "enabled": True,
        "default_permission": "deny",
        "rules": rules,
        "subjects": [{"id": user, "usernames": [user]} for user in users],
        "policies": policies,
    }


def router_auth(users_file: str) -> dict[str, Any]:
    """What a router adds to its config to admit only the dictionary's users and enforce the roles (with one
    subject per worker of its own that the dictionary lists)."""
    named = [user.removeprefix(NAMED_WORKER) for user in _read_users(Path(users_file)) if user.startswith(NAMED_WORKER)]
    return {"transport/auth/usrpwd": {"dictionary_file": users_file}, "access_control": access_control(named)}


def write_credentials(directory: Path) -> Path:
    """Fresh credentials in `directory` (made 0700 if new); any already there are replaced. Returns it."""
    directory = Path(directory).resolve()
    directory.mkdir(parents=True, exist_ok=True)
    directory.chmod(0o700)
    _write_users(directory, {role: secrets.token_urlsafe(24) for role in ROLES})
    _write_authority(directory)
    for name in KEYS:
        write_private(directory / name, secrets.token_urlsafe(32))
    return directory


def ensure_credentials(directory: Path) -> Path:
    """The credentials in `directory`: all written afresh where a password file is missing. What an older release
    did not write is added and the passwords stay: a missing key, or the CA and certificates (the role files gain
    their TLS section)."""
    directory = Path(directory)
    if not all((directory / name).is_file() for name in PASSWORD_FILES):
        return write_credentials(directory)
    if not all((directory / name).is_file() for name in ("router.json5", *AUTHORITY_FILES)):
        _write_authority(directory)
    for name in KEYS:
        if not (directory / name).is_file():
            write_private(directory / name, secrets.token_urlsafe(32))
    return directory.resolve()


def add_worker(directory: Path, name: str) -> Path:
    """worker-<name>.json5 in `directory` (whose credentials it ensures): a worker of its own, with a password and
    a client certificate of its own; its user joins users.txt, which a router reads when it starts. Written again,
    it gets a fresh password. Returns the file."""
    keys.check_name("worker", name)
    directory = ensure_credentials(directory)
    user = NAMED_WORKER + name
    users = {**_read_users(directory / "users.txt"), user: secrets.token_urlsafe(24)}
    _write_users(directory, users)
    authority = _read_authority(directory)
    return _write_session_config(directory, user, users[user], authority)


def worker_name(user: str | None) -> str | None:
    """The worker a user is for (worker-<name>: a worker of its own), or None for any other user."""
    return user.removeprefix(NAMED_WORKER) if user and user.startswith(NAMED_WORKER) else None


def _write_users(directory: Path, passwords: dict[str, str]) -> None:
    write_private(directory / "users.txt", "".join(f"{user}:{password}\n" for user, password in passwords.items()))


def _read_users(users_file: Path) -> dict[str, str]:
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
    for user, password in _read_users(directory / "users.txt").items():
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
    """<user>.json5: the user's password, and a client certificate for it (common name: the user)."""
    from linguafluid.bus import certificates

    tls = certificates.tls_section(authority.certificate, certificates.issue(authority, user), server=False)
    config = {"transport": {"auth": {"usrpwd": {"user": user, "password": password}}, "link": {"tls": tls}}}
    path = directory / f"{user}.json5"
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
        metavar="NAME",
        help="also write worker-NAME.json5: a worker of its own, allowed only its own keys (restart the router)",
    )
    parser.add_argument(
        "--router-host",
        action="append",
        default=[],
        metavar="NAME",
        help="a name or address other hosts reach the router by: its certificate is issued again to include it",
    )
    args = parser.parse_args(argv)
    directory = args.dir or default_directory()
    directory = write_credentials(directory) if args.renew else ensure_credentials(directory)
    if args.router_host:
        write_router_certificate(directory, args.router_host)
    for name in args.worker:
        try:
            print(f"# wrote {add_worker(directory, name)}", flush=True)
        except ValueError as error:
            parser.error(str(error))
    print(f"export LF_CREDENTIALS_DIR={shlex.quote(str(directory))}")


if __name__ == "__main__":
    main()
