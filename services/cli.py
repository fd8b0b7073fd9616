"""The `linguafluid` command.

linguafluid up [SERVICE...] [--scale SERVICE=N] [--profile P] [--exit-code-from SERVICE] [-f FILE]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from linguafluid.stack import Stack, StackError


def _scale(text: str) -> tuple[str, int]:
    name, _, count = text.partition("=")
    if not name or not count.isdigit() or int(count) < 1:
        raise argparse.ArgumentTypeError(f"--scale takes SERVICE=N with N >= 1, not {text!r}")
    return name, int(count)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="linguafluid")
    sub = parser.add_subparsers(dest="command", required=True)
    up = sub.add_parser("up", help="run docker-compose.yml's services natively as processes")
    up.add_argument("services", nargs="*", help="services to start (with their dependencies); default: all")
    up.add_argument("-f", "--file", type=Path, default=Path("docker-compose.yml"))
    up.add_argument("--scale", type=_scale, action="append", default=[], metavar="SERVICE=N")
    up.add_argument("--profile", action="append", default=[], help="also start services of this profile")
    up.add_argument("--exit-code-from", default=None, metavar="SERVICE", help="stop all when it exits; its code")
    up.add_argument("--abort-on-container-exit", action="store_true", help="stop all when any service exits")
    args = parser.parse_args(argv)
    try:
        stack = Stack(args.file, scale=dict(args.scale), profiles=args.profile)
        code = stack.up(args.services, exit_code_from=args.exit_code_from, abort_on_exit=args.abort_on_container_exit)
    except (StackError, FileNotFoundError) as error:
        print(f"linguafluid up: error: {error}", file=sys.stderr)
        raise SystemExit(1) from None
    raise SystemExit(code)


if __name__ == "__main__":
    main()
