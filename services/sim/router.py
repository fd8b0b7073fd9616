"""`python -m linguafluid.sim.router --listen tcp/0.0.0.0:7447`: a Zenoh router for workers on many hosts.

Workers and trainers connect to it (`--connect tcp/<router-host>:7447` or LF_ZENOH_CONNECT) and find each other
through it: liveliness tokens, queries and state publications all route across.
"""

from __future__ import annotations

import argparse
import logging
import signal
import threading

from linguafluid.sim.transport import open_session


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m linguafluid.sim.router", description=__doc__.split("\n")[0])
    parser.add_argument("--listen", action="append", default=[], metavar="ENDPOINT", help="default: tcp/0.0.0.0:7447")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    listen = args.listen or ["tcp/0.0.0.0:7447"]
    with open_session(listen=listen, mode="router"):
        logging.getLogger("linguafluid.sim").info("zenoh router listening on %s", ", ".join(listen))
        stop.wait()


if __name__ == "__main__":
    main()
