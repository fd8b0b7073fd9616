"""`python -m linguafluid.dashboard [--connect ENDPOINT] [--host H] [--port 8200]` (also `linguafluid dashboard`):
the live dashboard on http://HOST:PORT/."""

from __future__ import annotations

import argparse
import logging
from functools import partial

import uvicorn
from linguafluid.dashboard.app import create_app
from linguafluid.sim.transport import open_session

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
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    app = create_app(partial(open_session, connect=args.connect, listen=args.listen))
    shown = "localhost" if args.host in ("0.0.0.0", "::") else args.host
    logging.getLogger("linguafluid.dashboard").info("dashboard on http://%s:%d/", shown, args.port)
    uvicorn.run(app, host=args.host, port=args.port, log_level="warning")


if __name__ == "__main__":
    main()
