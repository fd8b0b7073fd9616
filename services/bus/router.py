"""`python -m linguafluid.bus.router --listen tcp/0.0.0.0:7447`: a Zenoh router for workers on many hosts.

Workers and trainers connect to it (`--connect tcp/<router-host>:7447` or LF_ZENOH_CONNECT) and find each other
through it: liveliness tokens, queries and state publications all route across. With `LF_ZENOH_USERS_FILE` (the
users.txt of `linguafluid credentials`) it admits only sessions holding one of its passwords and enforces each
role's access (`linguafluid.bus.access`); with `LF_ZENOH_CONFIG` naming that folder's router.json5 it speaks
mutual TLS (`tcp/` endpoints taken as `tls/`). With `--guard`, HAProxy takes the endpoint and the router listens on a
loopback port of its own behind it (`linguafluid.bus.guard`: what Zenoh cannot do against a flood of sockets from
anyone). `linguafluid up` and docker-compose.yml run it so. With `--local-socket PATH` (or LF_ZENOH_LOCAL_SOCKET;
`linguafluid up` sets it) it also listens on a unix socket in a private folder, for this host's own processes:
no other user can reach it, and it skips both the guard's hop and TLS (a session there is its user's by its
password, `linguafluid.bus.access.access_control`).
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import signal
import stat
import threading
from pathlib import Path

from linguafluid.bus.guard import GuardError, guarded
from linguafluid.bus.session import carries_certificate, configured, open_session, over_tls
from linguafluid.local import free_port
from linguafluid.settings import is_loopback

log = logging.getLogger("linguafluid.sim")


def _loopback(endpoint: str) -> bool:
    """Whether a Zenoh endpoint (tcp/127.0.0.1:7447, tcp/[::1]:7447, tcp/localhost:7447) stays on this machine."""
    return is_loopback(endpoint.split("/", 1)[-1].rsplit(":", 1)[0].strip("[]"))


def _host_port(endpoint: str) -> tuple[str, int]:
    """(host, port) of a tcp/ or tls/ endpoint."""
    address = endpoint.split("/", 1)[-1].split("#", 1)[0]
    host, _, port = address.rpartition(":")
    return host.strip("[]"), int(port)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m linguafluid.bus.router", description=__doc__.split("\n")[0])
    parser.add_argument("--listen", action="append", default=[], metavar="ENDPOINT", help="default: tcp/127.0.0.1:7447")
    parser.add_argument(
        "--guard",
        action="store_true",
        help="HAProxy takes the endpoint (one) and hands the router only TLS clients (linguafluid.bus.guard)",
    )
    parser.add_argument(
        "--local-socket",
        type=Path,
        default=os.environ.get("LF_ZENOH_LOCAL_SOCKET") or None,
        metavar="PATH",
        help="also a unix socket for this host's own processes, in a folder of mode 0700 (LF_ZENOH_LOCAL_SOCKET)",
    )
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    listen = args.listen or ["tcp/127.0.0.1:7447"]
    users_file = os.environ.get("LF_ZENOH_USERS_FILE") or None
    beyond = [endpoint for endpoint in listen if not _loopback(endpoint)]
    if beyond and not users_file and os.environ.get("LF_ZENOH_ALLOW_OPEN", "").lower() not in ("1", "true", "yes"):
        parser.error(
            f"refusing to listen on {', '.join(beyond)} with no credentials: anyone who reaches it could pose as a "
            "worker. Set LF_ZENOH_USERS_FILE (linguafluid credentials writes one), listen on 127.0.0.1, or set "
            "LF_ZENOH_ALLOW_OPEN=true."
        )
    if args.guard and len(listen) != 1:
        parser.error("--guard takes one --listen endpoint")
    public = listen
    if args.guard:  # the router behind the guard, on loopback only
        scheme = listen[0].split("/", 1)[0]
        listen = [f"{scheme}/127.0.0.1:{free_port()}"]
    if args.local_socket is not None:
        folder = args.local_socket.resolve().parent
        if not folder.is_dir() or stat.S_IMODE(folder.stat().st_mode) & 0o077:
            parser.error(f"--local-socket {args.local_socket}: its folder must exist and be private (mode 0700)")
        args.local_socket.unlink(missing_ok=True)  # a stale one, from a router that did not stop
        listen = [*listen, f"unixsock-stream/{args.local_socket.resolve()}"]
    with contextlib.ExitStack() as stack:
        stack.enter_context(open_session(listen=listen, mode="router", users_file=users_file))
        access = "credentials and access control" if users_file else "no authentication: anyone who reaches it may join"
        tls = carries_certificate(configured())
        if tls:
            public, access = over_tls(public), f"mutual TLS, {access}"
        guard = None
        if args.guard:
            try:
                guard = stack.enter_context(guarded(_host_port(public[0]), _host_port(listen[0]), tls=tls))
            except GuardError as error:
                parser.exit(2, f"{parser.prog}: error: {error}\n")
            access += f"; behind its guard, HAProxy: the router itself on {over_tls(listen)[0]}"
        if args.local_socket is not None:
            access += f"; and on unixsock-stream/{args.local_socket.resolve()} for this host's own processes"
        log.info("zenoh router listening on %s (%s)", ", ".join(public), access)
        while not stop.wait(1.0):
            if guard is not None and guard.poll() is not None:
                log.error("the guard (HAProxy) exited with %s; stopping the router", guard.returncode)
                raise SystemExit(1)


if __name__ == "__main__":
    main()
