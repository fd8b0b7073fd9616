"""`python -m linguafluid.sim (--task TASK | --env-id ID [--import MOD ...]) [--envs N] [--id W] [--listen E |
--connect E] [--env KEY=VALUE ...]`: a worker hosting N envs of one task of the registry (linguafluid.sim.tasks),
or of any registered Gymnasium id."""

from __future__ import annotations

import argparse
import logging
import os
import signal
import socket
import threading

from linguafluid.bus.credentials import worker_identity
from linguafluid.bus.session import configured_user, open_session
from linguafluid.sim.tasks import TASKS, parse_make_argument, task_for
from linguafluid.sim.worker import SimWorker


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m linguafluid.sim", description="Serve N envs over Zenoh.")
    parser.add_argument(
        "--task", default=None, help=f"{', '.join(sorted(TASKS))}, or a name for the --env-id's task (default: derived)"
    )
    parser.add_argument(
        "--env-id",
        default=None,
        help="any registered Gymnasium id (CartPole-v1), or another version of the task's env (its record lists them)",
    )
    parser.add_argument(
        "--import",
        dest="imports",
        action="append",
        default=[],
        metavar="MODULE",
        help="import this module first, for the ids it registers (repeatable)",
    )
    parser.add_argument("--envs", type=int, default=None, help="envs hosted by this worker (default: the task's)")
    parser.add_argument(
        "--id", default=None, help="worker id (default: the name its credentials are for, else <hostname>-<pid>)"
    )
    parser.add_argument("--listen", action="append", default=[], metavar="ENDPOINT", help="e.g. tcp/0.0.0.0:7447")
    parser.add_argument("--connect", action="append", default=[], metavar="ENDPOINT", help="e.g. tcp/router:7447")
    parser.add_argument("--mode", choices=("peer", "client"), default=None, help="zenoh mode (default peer)")
    parser.add_argument(
        "--backend",
        default=None,
        help="the task's compute backend, where it has several ("
        + "; ".join(f"{task.name}: {', '.join(task.backends)}" for task in TASKS.values() if task.backends)
        + "; the first is the default)",
    )
    parser.add_argument(
        "--frame-fps", type=float, default=4.0, help="most frames a second while a dashboard watches (0: none)"
    )
    parser.add_argument(
        "--env", action="append", default=[], metavar="KEY=VALUE", help="env make argument, e.g. xi0=6 (repeatable)"
    )
    args = parser.parse_args(argv)
    if args.task is None and args.env_id is None:
        parser.error("give --task TASK or --env-id ID")
    try:
        task = task_for(args.task, args.env_id, args.imports)
        make_kwargs = dict(parse_make_argument(item) for item in args.env)
    except ValueError as error:
        parser.error(str(error))
    args.envs = task.worker_envs if args.envs is None else args.envs
    if args.envs < 1:
        parser.error("--envs must be at least 1")
    if args.backend is not None:
        if args.backend not in task.backends:
            known = ", ".join(task.backends) or "none: its env takes no backend"
            parser.error(f"task {task.name!r} has no backend {args.backend!r} (its backends: {known})")
        make_kwargs["backend"] = args.backend
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    user = configured_user()
    identity = worker_identity(user)  # a worker's credentials allow only its own keys, of its own task
    if identity is None and user is not None:
        parser.error(
            f"these credentials (LF_ZENOH_CONFIG) are {user}'s, which cannot serve a worker: give the worker its own "
            f"(linguafluid credentials --worker NAME={task.name})"
        )
    own_task, own_name = identity or (None, None)
    if own_name and args.id not in (None, own_name):
        parser.error(
            f"--id {args.id}: these credentials (LF_ZENOH_CONFIG) are worker {own_name}'s, which may declare only its "
            f"own keys: leave --id out or give --id {own_name}"
        )
    if own_task and own_task != task.name:
        parser.error(
            f"task {task.name}: these credentials (LF_ZENOH_CONFIG) are worker {own_name}'s of task {own_task}, which "
            f"may serve only that task: linguafluid credentials --worker {own_name}={task.name} binds it to this one"
        )
    worker_id = args.id or own_name or f"{socket.gethostname()}-{os.getpid()}"
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    with open_session(connect=args.connect, listen=args.listen, mode=args.mode) as session:
        SimWorker(task, args.envs, worker_id, session, make_kwargs, frame_fps=args.frame_fps, env_id=args.env_id).serve(
            stop
        )
    logging.getLogger("linguafluid.sim").info("worker %s stopped", worker_id)


if __name__ == "__main__":
    main()
