"""Zenoh credentials and access control for a LinguaFluid bus: who may join, and what each role may do on it.

`write_credentials(directory)` makes, with a fresh random password per role:

    users.txt        the router's user:password dictionary (Zenoh's usrpwd authentication)
    worker.json5     sim workers: answer queries, publish states and frames, declare worker tokens (lf/sim/**)
    trainer.json5    trainers: query workers, watch their tokens (lf/sim/**), publish progress (lf/train/**)
    observer.json5   dashboards and `watch`: subscribe and watch tokens, nothing else
    embedder.key     an API key for the embedder (LF_EMBEDDER_API_KEY_FILE)
    dashboard.key    the dashboard's key (LF_DASHBOARD_API_KEY_FILE): a browser opens /?key=<it> once

Every session the project opens reads the Zenoh config file named by `LF_ZENOH_CONFIG` (`transport.zenoh_config`),
so a process gets its role by that one variable. A router given the dictionary (`LF_ZENOH_USERS_FILE`) admits only
sessions with a password from it, and enforces `access_control()`, deny by default: a trainer or a dashboard
cannot declare a worker's token or answer a worker's queries, so it cannot pose as a worker. Files are written
0600 in a 0700 directory.
"""

from __future__ import annotations

import argparse
import json
import os
import secrets
import shlex
from pathlib import Path
from typing import Any

ROLES = ("worker", "trainer", "observer")
KEYS = ("embedder.key", "dashboard.key")
PASSWORD_FILES = ("users.txt", *(f"{role}.json5" for role in ROLES))
FILES = (*PASSWORD_FILES, *KEYS)

# (role, flow) -> what the router lets that role's sessions send (ingress) and receive (egress), and where.
_SIM, _TRAIN, _ALL = ["lf/sim/**"], ["lf/train/**"], ["lf/**"]
_RULES: dict[tuple[str, str], list[tuple[list[str], list[str]]]] = {
    # (liveliness_query: a worker's healthcheck asks whether its token is up)
    ("worker", "ingress"): [(["declare_queryable", "reply", "put", "liveliness_token", "liveliness_query"], _SIM)],
    ("worker", "egress"): [(["query", "declare_subscriber", "liveliness_token"], _SIM)],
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


def access_control() -> dict[str, Any]:
    """Zenoh's `access_control` section: deny by default, each role allowed what `_RULES` lists."""
    rules, policies = [], []
    for (role, flow), grants in _RULES.items():
        for i, (messages, key_exprs) in enumerate(grants):
            rule_id = f"{role}-{flow}-{i}"
            rules.append(
                {
                    "id": rule_id,
                    "messages": messages,
                    "flows": [flow],
                    "permission": "allow",
                    "key_exprs": key_exprs,
                }
            )
            policies.append({"rules": [rule_id], "subjects": [role]})
    subjects = [{"id": role, "usernames": [role]} for role in ROLES]
    return {
        "enabled": True,
        "default_permission": "deny",
        "rules": rules,
        "subjects": subjects,
        "policies": policies,
    }


def _write_private(path: Path, text: str) -> None:
    descriptor = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(descriptor, "w") as file:
        file.write(text)
    path.chmod(0o600)


def router_auth(users_file: str) -> dict[str, Any]:
    """What a router adds to its config to admit only the dictionary's users and enforce the roles."""
    return {"transport/auth/usrpwd": {"dictionary_file": users_file}, "access_control": access_control()}


def write_credentials(directory: Path) -> Path:
    """Fresh credentials in `directory` (made 0700 if new); any already there are replaced. Returns it."""
    directory = Path(directory).resolve()
    directory.mkdir(parents=True, exist_ok=True)
    directory.chmod(0o700)
    passwords = {role: secrets.token_urlsafe(24) for role in ROLES}
    _write_private(directory / "users.txt", "".join(f"{user}:{password}\n" for user, password in passwords.items()))
    for role in ROLES:
        config = {"transport": {"auth": {"usrpwd": {"user": role, "password": passwords[role]}}}}
        _write_private(directory / f"{role}.json5", json.dumps(config, indent=2))
    for name in KEYS:
        _write_private(directory / name, secrets.token_urlsafe(32))
    return directory


def ensure_credentials(directory: Path) -> Path:
    """The credentials in `directory`: all written afresh where a password file is missing; a missing key alone
    (one that an older release did not write) is added, and the passwords stay."""
    directory = Path(directory)
    if not all((directory / name).is_file() for name in PASSWORD_FILES):
        return write_credentials(directory)
    for name in KEYS:
        if not (directory / name).is_file():
            _write_private(directory / name, secrets.token_urlsafe(32))
    return directory.resolve()


def default_directory() -> Path:
    """`LF_CREDENTIALS_DIR`, else ~/.config/linguafluid/credentials."""
    return Path(os.environ.get("LF_CREDENTIALS_DIR") or Path.home() / ".config" / "linguafluid" / "credentials")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="linguafluid credentials",
        description="Write the stack's Zenoh passwords, access roles and embedder key (once), and print the "
        'LF_CREDENTIALS_DIR that docker-compose.yml reads: eval "$(linguafluid credentials)" && docker compose up',
    )
    parser.add_argument(
        "--dir", type=Path, default=None, help="default: $LF_CREDENTIALS_DIR or ~/.config/linguafluid/credentials"
    )
    parser.add_argument("--renew", action="store_true", help="replace existing credentials with fresh ones")
    args = parser.parse_args(argv)
    directory = args.dir or default_directory()
    directory = write_credentials(directory) if args.renew else ensure_credentials(directory)
    print(f"export LF_CREDENTIALS_DIR={shlex.quote(str(directory))}")


if __name__ == "__main__":
    main()
