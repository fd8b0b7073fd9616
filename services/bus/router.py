"""`python -m linguafluid.bus.router --listen tcp/0.0.0.0:7447`: a Zenoh router for workers on many hosts.

Workers and trainers connect to it (`--connect tcp/<router-host>:7447` or LF_ZENOH_CONNECT) and find each other
through it: liveliness tokens, queries and state publications all route across. With `LF_ZENOH_USERS_FILE` (the
users.txt of `linguafluid credentials`) it admits only sessions holding one of its passwords and enforces each
role's access (`linguafluid.bus.credentials`); with `LF_ZENOH_CONFIG` naming that folder's router.json5 it speaks
mutual TLS (`tcp/` endpoints taken as `tls/`). `linguafluid up` and docker-compose.yml run it so.
"""

from __future__ import annotations

import argparse
import logging
import os
import signal
import threading

from linguafluid.bus.session import carries_certificate, configured, open_session, over_tls
from linguafluid.settings import is_loopback


def _loopback(endpoint: str) -> bool:
    """Whether a Zenoh endpoint (tcp/127.0.0.1:7447, tcp/[::1]:7447, tcp/localhost:7447) stays on this machine."""
    return is_loopback(endpoint.split("/", 1)[-1].rsplit(":", 1)[0].strip("[]"))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m linguafluid.bus.router", description=__doc__.split("\n")[0])
    parser.add_argument("--listen", action="append", default=[], metavar="ENDPOINT", help="default: tcp/127.0.0.1:7447")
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
    with open_session(listen=listen, mode="router", users_file=users_file):
        access = "credentials and access control" if users_file else "no authentication: anyone who reaches it may join"
        if carries_certificate(configured()):
            listen, access = over_tls(listen), f"mutual TLS, {access}"
        logging.getLogger("linguafluid.sim").info("zenoh router listening on %s (%s)", ", ".join(listen), access)
        stop.wait()


if __name__ == "__main__":
    main()
