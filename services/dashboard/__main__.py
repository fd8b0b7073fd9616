"""`python -m linguafluid.dashboard [--connect ENDPOINT] [--host H] [--port 8200]` (also `linguafluid dashboard`):
the live dashboard on http://HOST:PORT/. Its key comes from LF_DASHBOARD_API_KEY or the file LF_DASHBOARD_API_KEY_FILE
names (never a flag: argv is public); without one it serves loopback only, unless LF_DASHBOARD_ALLOW_OPEN=true."""

from __future__ import annotations

import argparse
import logging
import os
from functools import partial

from linguafluid.bus.session import open_session
from linguafluid.dashboard.access import open_to_the_network
from linguafluid.dashboard.app import create_app
from linguafluid.http_server import serve
from linguafluid.settings import read_secret

DEFAULT_PORT = 8200


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m linguafluid.dashboard", description="The live dashboard: workers, frames, sentences, curves."
    )
    parser.add_argument("--connect", action="append", default=[], metavar="ENDPOINT", help="e.g. tcp/router:7447")
    parser.add_argument("--listen", action="append", default=[], metavar="ENDPOINT", help="zenoh endpoint to listen on")
    parser.add_argument("--host", default="127.0.0.1", help="HTTP address (0.0.0.0 in a container)")
    parser.add_argument("--port", type=int, default=DEFAULT_PORT)
    return parser


def main(argv: list[str] | None = None) -> None:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        key = read_secret("LF_DASHBOARD_API_KEY")
    except ValueError as error:
        parser.error(str(error))
    allow_open = os.environ.get("LF_DASHBOARD_ALLOW_OPEN", "").lower() in ("1", "true", "yes")
    if open_to_the_network(args.host, key) and not allow_open:
        parser.error(
            f"refusing to serve {args.host} with no key: anyone who reaches it would see every run. Set "
            "LF_DASHBOARD_API_KEY_FILE (linguafluid credentials writes dashboard.key), serve 127.0.0.1, or set "
            "LF_DASHBOARD_ALLOW_OPEN=true."
        )
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    app = create_app(partial(open_session, connect=args.connect, listen=args.listen), api_key=key)
    shown = "localhost" if args.host in ("0.0.0.0", "::") else args.host
    access = "its key required: open /?key=<dashboard.key> once" if key else "no key: open to whoever reaches it"
    logging.getLogger("linguafluid.dashboard").info("dashboard on http://%s:%d/ (%s)", shown, args.port, access)
    serve(app, args.host, args.port, log_level="warning")


if __name__ == "__main__":
    main()
