"""Zenoh sessions as LinguaFluid opens them: the Zenoh config file named by `LF_ZENOH_CONFIG` where one is set
(credentials and, for a router, access control: `linguafluid.bus.credentials`), explicit endpoints, multicast
scouting off unless asked for."""

from __future__ import annotations

import json
import logging
import os
import time
from typing import Any

import zenoh
from linguafluid.bus.access import router_auth
from linguafluid.proto import keys
from linguafluid.settings import ZenohSettings

log = logging.getLogger("linguafluid.sim")

# The largest message a session accepts; Zenoh drops one far larger unread (the link stays up). Its check is loose
# near the bound: probes of 9-12 MiB at this 8 MiB bound were delivered after an earlier oversized message, while
# 16 MiB and more never were; a worker's own size check (`too_large`) guards what gets through. Zenoh's default is
# 1 GiB. The largest LinguaFluid sends is a dashboard frame, at most a few hundred KB even as raw RGB
# (tests/sim/test_frames.py keeps every task's under a quarter of this); requests are a few KB.
MAX_MESSAGE_BYTES = 8 * 1024 * 1024
# How long a publication (the state stream, frames) waits for a free batch in a link's send queue before Zenoh drops
# it. Zenoh's default, 1 ms, is shorter than a scheduling hiccup on a loaded 2-core machine: with both cores busy,
# 2 of 8 runs of tests/sim/test_remote.py::test_state_stream_and_sigterm lost a step's update (and with it any
# episode return it carried); at 10 ms, 0 of 8. A link that is really stuck still drops, after 10 ms, and never
# blocks the sender for good.
WAIT_BEFORE_DROP_US = 10_000
# A link that has not finished its handshake (and so its authentication) within ACCEPT_TIMEOUT_MS is closed, and
# at most ACCEPT_PENDING such links wait at once. Zenoh's defaults, 10 s and 100, let about 120 idle TCP sockets
# opened by anyone, with no credentials, keep every new session out of a router; a handshake here takes a few ms
# (tens over a WAN). tests/sim/test_bus_security.py holds 300 idle sockets open while sessions join.
ACCEPT_TIMEOUT_MS = 2_000
ACCEPT_PENDING = 1_024


def zenoh_config(
    *,
    connect: list[str] | None = None,
    listen: list[str] | None = None,
    mode: str | None = None,
    multicast_scouting: bool = False,
    users_file: str | None = None,
) -> zenoh.Config:
    """Endpoints from the arguments, else from LF_ZENOH_CONNECT / LF_ZENOH_LISTEN / LF_ZENOH_MODE.

    Default mode: "client" for a session that connects to one endpoint and listens on none (a router, or a single
    worker: a router does not forward between peers, which would have to reach each other directly); "peer" for
    one that listens or connects to several workers directly (a client keeps one connection only).

    `users_file` (a router's): admit only sessions with a password from this user:password dictionary, and
    enforce LinguaFluid's roles (`linguafluid.bus.access.access_control`).

    A config file with a certificate (every role's file from `linguafluid credentials`) makes the session speak
    TLS: `tcp/host:port` endpoints become `tls/host:port`, so LF_ZENOH_CONNECT and the commands' --connect read
    the same with or without TLS.
    """
    settings = ZenohSettings()  # LF_ZENOH_CONNECT / LF_ZENOH_LISTEN / LF_ZENOH_MODE, validated
    connect = connect if connect else settings.connect_endpoints
    listen = listen if listen else settings.listen_endpoints
    mode = mode or settings.mode or ("client" if len(connect) == 1 and not listen else "peer")
    if mode not in ("peer", "client", "router"):
        raise ValueError(f"zenoh mode must be peer, client or router, not {mode!r}")
    config = _base_config(settings.config)
    if carries_certificate(config):  # mutual TLS, from the role's file: a tcp/ endpoint is taken as its tls/ twin
        connect, listen = over_tls(connect), [_with_handshake_timeout(endpoint) for endpoint in over_tls(listen)]
    config.insert_json5("mode", json.dumps(mode))
    config.insert_json5("connect/endpoints", json.dumps(connect))
    config.insert_json5("listen/endpoints", json.dumps(listen))
    config.insert_json5("scouting/multicast/enabled", json.dumps(multicast_scouting))
    config.insert_json5("connect/retry", json.dumps({"period_init_ms": 100, "period_max_ms": 1000}))
    config.insert_json5("transport/link/rx/max_message_size", json.dumps(MAX_MESSAGE_BYTES))
    config.insert_json5("transport/link/tx/queue/congestion_control/drop/wait_before_drop", str(WAIT_BEFORE_DROP_US))
    config.insert_json5("transport/unicast/accept_timeout", str(ACCEPT_TIMEOUT_MS))
    config.insert_json5("transport/unicast/accept_pending", str(ACCEPT_PENDING))
    if users_file:
        if not os.path.isfile(users_file):
            raise FileNotFoundError(f"LF_ZENOH_USERS_FILE={users_file}: no such file (see linguafluid credentials)")
        local_socket = any(endpoint.startswith("unixsock-stream/") for endpoint in listen)
        auth = router_auth(users_file, certificates=carries_certificate(config), local_socket=local_socket)
        for key, value in auth.items():
            config.insert_json5(key, json.dumps(value))
    return config


_CERTIFICATES = [
    f"transport/link/tls/{side}_certificate{form}" for side in ("connect", "listen") for form in ("", "_base64")
]


def carries_certificate(config: zenoh.Config) -> bool:
    """Whether a Zenoh config presents a TLS certificate of its own (a client's or a listener's)."""
    return any(json.loads(config.get_json(key)) for key in _CERTIFICATES)


def configured() -> zenoh.Config:
    """The config file LF_ZENOH_CONFIG names, as read (Zenoh's defaults where none is named)."""
    return _base_config(ZenohSettings().config)


def configured_user() -> str | None:
    """The usrpwd user of the config file LF_ZENOH_CONFIG names, if any."""
    return json.loads(configured().get_json("transport/auth/usrpwd/user"))


def over_tls(endpoints: list[str]) -> list[str]:
    """The endpoints with tcp/ ones as tls/ (what a session whose config carries a certificate connects to)."""
    return [f"tls/{endpoint[4:]}" if endpoint.startswith("tcp/") else endpoint for endpoint in endpoints]


def _with_handshake_timeout(endpoint: str) -> str:
    """A tls/ listening endpoint that closes a link still short of its TLS handshake after ACCEPT_TIMEOUT_MS: the
    TLS listener's own bound (10 s by default), which it applies before Zenoh's accept_timeout starts."""
    if not endpoint.startswith("tls/") or "tls_handshake_timeout_ms" in endpoint:
        return endpoint
    return f"{endpoint}{';' if '#' in endpoint else '#'}tls_handshake_timeout_ms={ACCEPT_TIMEOUT_MS}"


def _base_config(path: str) -> zenoh.Config:
    """The config file's settings (LF_ZENOH_CONFIG), or Zenoh's defaults; endpoints and mode go on top of them."""
    if not path:
        return zenoh.Config()
    if not os.path.isfile(path):
        raise FileNotFoundError(f"LF_ZENOH_CONFIG={path}: no such file (linguafluid credentials writes one per role)")
    try:
        return zenoh.Config.from_file(path)
    except zenoh.ZError as error:
        raise ValueError(f"LF_ZENOH_CONFIG={path}: not a Zenoh config: {error}") from None


def open_session(*, wait_s: float = 60.0, **options: Any) -> zenoh.Session:
    """Open a session; a client whose endpoints do not answer yet (its router or workers still starting) retries
    for up to `wait_s` seconds, then raises ConnectionError naming the endpoints."""
    deadline = time.monotonic() + wait_s
    announced = False
    while True:
        try:
            return zenoh.open(zenoh_config(**options))
        except zenoh.ZError as error:
            if "Unable to connect" not in str(error) or time.monotonic() > deadline:
                raise ConnectionError(f"zenoh could not connect: {error}") from None
            if not announced:
                log.info("waiting for zenoh endpoints to answer (%s)", str(error).split("!")[0])
                announced = True
            time.sleep(0.2)


def discover_workers(session: zenoh.Session, task: str, timeout: float = 1.0) -> list[str]:
    """Ids of the workers of `task` whose liveliness tokens are up now, sorted; a token that names no worker (a
    wildcard, declared by a session that is not a worker) is skipped with a warning."""
    found = set()
    for reply in session.liveliness().get(keys.workers_pattern(task), timeout=timeout):
        if reply.ok is not None:
            try:
                found.add(keys.parse_worker_key(str(reply.ok.key_expr))[1])
            except ValueError as error:
                log.warning("skipped a liveliness token that names no worker: %s", error)
    return sorted(found)
