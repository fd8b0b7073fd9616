"""`python -m linguafluid.sim.health (--task pendulum | --env-id ID)`: exit 0 when a worker of the task has its
liveliness token up on the bus, 1 otherwise. The sims' healthcheck in docker-compose.yml: a worker is healthy once
trainers can find it. Connects as the environment says (LF_ZENOH_CONNECT, LF_ZENOH_CONFIG), like the worker it checks.
"""

from __future__ import annotations

import argparse
import sys

from linguafluid.bus.session import discover_workers, open_session
from linguafluid.proto import keys


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m linguafluid.sim.health", description=__doc__.split("\n")[0])
    names = parser.add_mutually_exclusive_group(required=True)
    names.add_argument("--task")
    names.add_argument("--env-id", help="a Gymnasium id served by a worker that named no --task")
    parser.add_argument("--connect", action="append", default=[], metavar="ENDPOINT")
    parser.add_argument("--timeout", type=float, default=3.0, help="seconds to wait for the bus and the answer")
    args = parser.parse_args(argv)
    if args.env_id is not None:
        from linguafluid.sim.tasks import task_for

        try:
            args.task = task_for(None, args.env_id).name
        except ValueError as error:
            parser.error(str(error))
    try:
        with open_session(connect=args.connect, wait_s=args.timeout) as session:
            workers = discover_workers(session, args.task, timeout=args.timeout)
    except ConnectionError as error:
        sys.exit(f"unhealthy: {error}")
    if not workers:
        sys.exit(f"unhealthy: no liveliness token on {keys.workers_pattern(args.task)}")
    print(f"healthy: {args.task} workers {', '.join(workers)}")


if __name__ == "__main__":
    main()
