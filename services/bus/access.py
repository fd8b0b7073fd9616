"""What each session of a LinguaFluid bus may do: the router's access control, deny by default. Each role
(trainer, observer, health) may send and receive what `_RULES` lists, each worker only on its own keys of its own
task (`_worker_rules`); `router_auth` is what a router adds to its config to admit only the users of the
credentials' dictionary and enforce it. The credentials themselves: `linguafluid.bus.credentials`."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from linguafluid.bus.credentials import LOCAL, ROLES, read_users, worker_identity, worker_user
from linguafluid.proto import keys

# (role, flow) -> what the router lets that role's sessions send (ingress) and receive (egress), and where.
_SIM, _TRAIN, _ALL = ["lf/sim/**"], ["lf/train/**"], ["lf/**"]
_LEASES = [keys.leases_pattern()]  # trainers' lease tokens, which a worker watches
_RULES: dict[tuple[str, str], list[tuple[list[str], list[str]]]] = {
    ("trainer", "ingress"): [
        (["query", "declare_liveliness_subscriber", "liveliness_query", "declare_subscriber"], _SIM),
        (["put", "liveliness_token"], _TRAIN),  # progress; the token that keeps its leases on workers
    ],
    # declarations a session receives tell its queriers and publishers that someone answers or listens
    ("trainer", "egress"): [
        (["reply", "liveliness_token", "put", "declare_queryable"], _SIM),
        (["declare_subscriber"], _TRAIN),
    ],
    ("observer", "ingress"): [(["declare_subscriber", "declare_liveliness_subscriber", "liveliness_query"], _ALL)],
    ("observer", "egress"): [(["put", "liveliness_token"], _ALL)],
    # a healthcheck asks whether a token is up (and hears the answer); it declares nothing
    ("health", "ingress"): [(["liveliness_query"], _SIM)],
    ("health", "egress"): [(["liveliness_token"], _SIM)],
}


def _worker_rules(task: str, name: str) -> dict[tuple[str, str], list[tuple[list[str], list[str]]]]:
    """A worker: what it sends (answers, states, frames, its token) only on its own keys of its own task; what it
    hears (queries, who subscribes to its frames) on lf/sim/**, as the router routes it only what reaches its keys;
    whether the trainer holding its lease is still up (lf/train/lease/*)."""
    own = [keys.worker_key(task, name), f"{keys.worker_key(task, name)}/**"]
    user = worker_user(name, task)
    return {
        (user, "ingress"): [
            (["declare_queryable", "reply", "put", "liveliness_token"], own),
            (["declare_liveliness_subscriber", "liveliness_query"], _LEASES),
        ],
        (user, "egress"): [
            (["query", "declare_subscriber", "liveliness_token"], _SIM),
            (["liveliness_token"], _LEASES),
        ],
    }


def access_control(
    workers: dict[str, str] | None = None, *, certificates: bool = False, local_socket: bool = False
) -> dict[str, Any]:
    """Zenoh's `access_control` section: deny by default, each role allowed what `_RULES` lists, and each worker
    (`workers`: name -> task; user worker-<name>@<task>) what `_worker_rules` does. With `certificates` (a router
    speaking mutual TLS), a session is a user's only where its certificate is that user's too (common name: the
    user): one role's certificate with another's password matches no subject, and may do nothing. With
    `local_socket` (the router also listens on a unix socket in the private credentials folder, for this host's own
    processes: `router --local-socket`), a session over that socket, which carries no certificate, is a user's by
    its password alone, there and nowhere else (the subject names the link protocol)."""
    grants_by_subject = dict(_RULES)
    for name, task in (workers or {}).items():
        grants_by_subject.update(_worker_rules(task, name))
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
            policies.append(
                {"rules": [rule_id], "subjects": [subject, *([f"{subject}{LOCAL}"] if local_socket else [])]}
            )
    users = [*ROLES, *(worker_user(name, task) for name, task in (workers or {}).items())]
    return {
        "enabled": True,
        "default_permission": "deny",
        "rules": rules,
        "subjects": [
            {"id": user, "usernames": [user], **({"cert_common_names": [user]} if certificates else {})}
            for user in users
        ]
        + [
            {"id": f"{user}{LOCAL}", "usernames": [user], "link_protocols": ["unixsock-stream"]}
            for user in users
            if local_socket
        ],
        "policies": policies,
    }


def router_auth(users_file: str, *, certificates: bool = False, local_socket: bool = False) -> dict[str, Any]:
    """What a router adds to its config to admit only the dictionary's users and enforce the roles (with one
    subject per worker the dictionary lists; a user of no role, such as an older release's shared `worker`, joins
    and may do nothing)."""
    identities = [worker_identity(user) for user in read_users(Path(users_file))]
    workers = {identity[1]: identity[0] for identity in identities if identity}
    acl = access_control(workers, certificates=certificates, local_socket=local_socket)
    return {"transport/auth/usrpwd": {"dictionary_file": users_file}, "access_control": acl}
