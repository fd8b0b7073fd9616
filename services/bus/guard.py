"""The connection guard in front of a Zenoh router: HAProxy in TCP mode, started by `linguafluid router --guard`.

Zenoh's router (eclipse-zenoh 1.x) cannot hold its port against someone without credentials: measured with
`bench/router_flood.py` (300 sockets on loopback), 300 idle sockets keep every new session out from 6 s into the
flood, a reconnect loop keeps them out for as long as it runs and leaves thousands of sockets in CLOSE-WAIT that
drain at a few a second after it stops, and a ClientHello sent a byte a second is never cut. Its accept timeout
and pending-link bound (`bus.session`) do not hold under that load.

So the router listens on a loopback port of its own, and HAProxy, built for this, takes the public endpoint and
forwards only what looks like a TLS client: a connection whose whole ClientHello has not arrived within
`HELLO_TIMEOUT_S` is closed by HAProxy, never reaching the router (idle sockets, slow hellos, reconnect loops
cost HAProxy a few bytes each); at most `PER_SOURCE` connections from one address at once and `BACKEND_CONNECTIONS`
handed to the router at once (the rest wait up to `QUEUE_TIMEOUT_S` in HAProxy). TLS stays end to end: HAProxy
reads the ClientHello's first bytes, never a key, so the router's mutual TLS, its certificate and every role's
access control are unchanged.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from linguafluid.local import stop_process

HELLO_TIMEOUT_S = 2.0  # a client's whole ClientHello must arrive within this
PER_SOURCE = 512  # connections one address may hold at once (loopback and a NAT count as one address)
HELLOS_PER_10_S = 50  # ClientHellos one address may send in 10 s: a session needs one
FRONT_CONNECTIONS = 8192  # connections HAProxy holds at once, all sources
BACKEND_CONNECTIONS = 256  # connections handed to the router at once
QUEUE_TIMEOUT_S = 2.0  # how long a connection waits in HAProxy for a slot at the router
IDLE_TIMEOUT_S = 60.0  # a session's link is never this quiet: Zenoh keeps it alive every few seconds


class GuardError(RuntimeError):
    """The guard cannot run (HAProxy missing, or it refused its configuration)."""


def haproxy_config(listen: tuple[str, int], router: tuple[str, int], *, tls: bool = True) -> str:
    """HAProxy's configuration: `listen` (host, port) forwarded to the router's loopback (host, port). A router
    that does not speak TLS gets the limits alone (there is no ClientHello to wait for)."""
    host, port = listen
    bind = f"[{host}]:{port}" if ":" in host else f"{host}:{port}"
    hello = "".join(
        f"    {rule}\n"
        for rule in (
            f"tcp-request inspect-delay {HELLO_TIMEOUT_S:g}s",
            "tcp-request content reject unless { req.ssl_hello_type 1 }",
            # hellos from one address, whatever becomes of them (eclipse-zenoh/zenoh#2685: each handshake that
            # fails at the router pauses its accepting for 100 ms)
            "tcp-request content track-sc1 src table hellos",
            "tcp-request content sc-inc-gpc0(1)",
            f"tcp-request content reject if {{ sc1_gpc0_rate(hellos) gt {HELLOS_PER_10_S} }}",
        )
        if tls
    )
    return f"""global
    maxconn {FRONT_CONNECTIONS + BACKEND_CONNECTIONS}

defaults
    mode tcp
    timeout connect 2s
    timeout client {IDLE_TIMEOUT_S:g}s
    timeout server {IDLE_TIMEOUT_S:g}s
    timeout queue {QUEUE_TIMEOUT_S:g}s

frontend zenoh
    bind {bind}
    maxconn {FRONT_CONNECTIONS}
    stick-table type ipv6 size 100k expire 30s store conn_cur
    tcp-request connection track-sc0 src
    tcp-request connection reject if {{ sc0_conn_cur gt {PER_SOURCE} }}
{hello}    default_backend router

backend router
    server router {router[0]}:{router[1]} maxconn {BACKEND_CONNECTIONS}

backend hellos
    stick-table type ipv6 size 100k expire 30s store gpc0_rate(10s)
"""


@contextmanager
def guarded(listen: tuple[str, int], router: tuple[str, int], *, tls: bool = True) -> Iterator[subprocess.Popen[bytes]]:
    """HAProxy in the foreground, a child process listening on `listen` for the router at `router`, stopped on the
    way out; a GuardError where it is not installed or refuses its configuration."""
    haproxy = shutil.which("haproxy") or next(
        (path for path in ("/usr/sbin/haproxy", "/usr/local/sbin/haproxy") if Path(path).is_file()), None
    )
    if haproxy is None:
        raise GuardError(
            "--guard needs HAProxy (Debian: apt-get install haproxy; `make setup` installs it, as the sim image does)"
        )
    with tempfile.TemporaryDirectory(prefix="linguafluid-guard-") as scratch:
        config = Path(scratch) / "haproxy.cfg"
        config.write_text(haproxy_config(listen, router, tls=tls))
        check = subprocess.run([haproxy, "-c", "-q", "-f", str(config)], capture_output=True, text=True)
        if check.returncode != 0:
            raise GuardError(f"HAProxy refused its configuration: {(check.stderr or check.stdout).strip()}")
        process = subprocess.Popen([haproxy, "-db", "-q", "-f", str(config)])
        try:
            yield process
        finally:
            stop_process(process, grace_s=10)
