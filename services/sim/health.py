"""`python -m linguafluid.sim.health (--task pendulum | --env-id ID | --router) [--config FILE]`: exit 0 when a
worker of the task has its liveliness token up on the bus (or, `--router`, when a session joins the router), 1
otherwise. The sims' and the router's healthcheck in docker-compose.yml: a worker is healthy once trainers can find
it, the router once a session with credentials gets through (a bare TCP connect passes while it refuses everyone).
Connects as the environment says (LF_ZENOH_CONNECT, LF_ZENOH_CONFIG), or `--config`: the health role's
health.json5, which may ask whether a token is up and declare nothing.
"""

from __future__ import annotations

import argparse
import os
import sys

from linguafluid.bus.session import discover_workers, open_session
from linguafluid.proto import keys


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m linguafluid.sim.health", description=__doc__.split("\n")[0])
    names = parser.add_mutually_exclusive_group(required=True)
    names.add_argument("--task")
    names.add_argument("--env-id", help="a Gymnasium id served by a worker that named no --task")
    names.add_argument("--router", action="store_true", help="only whether a session joins the router")
    parser.add_argument("--connect", action="append", default=[], metavar="ENDPOINT")
    parser.add_argument("--config", default=None, help="the Zenoh config to join with (default: LF_ZENOH_CONFIG)")
    parser.add_argument("--timeout", type=float, default=3.0, help="seconds to wait for the bus and the answer")
    args = parser.parse_args(argv)
    if args.config is not None:
        os.environ["LF_ZENOH_CONFIG"] = args.config
    if args.env_id is not None:
        from linguafluid.sim.tasks import task_for

        try:
            args.task = task_for(None, args.env_id).name
        except ValueError as error:
            parser.error(str(error))
    try:
        with open_session(connect=args.connect, wait_s=args.timeout) as session:
            if args.router:
                print(f"healthy: joined the router as {session.zid()}")
                return
            workers = discover_workers(session, args.task, timeout=args.timeout)
    except (ConnectionError, FileNotFoundError, ValueError) as error:
        sys.exit(f"unhealthy: {error}")
    if not workers:
        sys.exit(f"unhealthy: no liveliness token on {keys.workers_pattern(args.task)}")
    print(f"healthy: {args.task} workers {', '.join(workers)}")


if __name__ == "__main__":
    main()
