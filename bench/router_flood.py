"""Whether new sessions join a locked router while someone without credentials floods its port, and after.

Through one router locked as `make run` locks it (mutual TLS, passwords, access control), side by side in one run
for each way in (`--via`): straight to the Zenoh router, and through the connection guard in front of it
(`linguafluid.bus.guard`, HAProxy), which is how `linguafluid up` and docker-compose.yml expose it. Floods:

- idle: N TCP sockets opened at once that never send a byte;
- reconnect: N sockets, each closed and opened again every second (a reconnect loop);
- hello then gone: connections that send a whole, valid TLS ClientHello and hang up, in a loop (the handshake fails
  at the router, which Zenoh's TLS listener answers by pausing its accept loop: eclipse-zenoh/zenoh#2685);
- slow hello: a TLS ClientHello sent one byte a second (is it cut, and when?).

The floods come from another address than the probe's (`--attacker`, 127.0.0.2: loopback has a whole /8), as an
attacker's would; the guard's limits are per address. A probe joins (opens a session with the trainer's
credentials, 3 s to get in) at 0.5 s, 6 s and 10 s into each flood and 0.5 s and 5 s after the flood ends; prints
each join's outcome and time, and the sockets the router process still holds in CLOSE-WAIT after the flood.

    python bench/router_flood.py [--sockets 300] [--hellos 100] [--via direct,guard] [--attacker 127.0.0.2]
"""

from __future__ import annotations

import argparse
import contextlib
import os
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _bus as bus
from _results import save_results

ATTACKER = ["127.0.0.2"]  # the floods' source address (--attacker)
JOINS_DURING = (0.5, 6.0, 10.0)
JOINS_AFTER = (0.5, 5.0)
# the first bytes of a TLS 1.3 ClientHello record (content type, version, length, handshake type...): enough for a
# server to be waiting for the rest
HELLO = bytes.fromhex("160301020001000200") + b"\x03\x03" + os.urandom(32)


def join(endpoint: str) -> float | None:
    """Seconds a session took to open, or None where it did not within 3 s (in a process of its own)."""
    script = (
        "import sys, time\n"
        "from linguafluid.bus.session import open_session\n"
        "start = time.monotonic()\n"
        "try:\n"
        "    open_session(connect=[sys.argv[1]], wait_s=3).close()\n"
        "except ConnectionError:\n"
        "    print('refused'); sys.exit(0)\n"
        "print(time.monotonic() - start)\n"
    )
    run = subprocess.run(
        [sys.executable, "-c", script, endpoint], env=bus.role_env("trainer"), capture_output=True, text=True
    )
    answer = run.stdout.strip().splitlines()[-1] if run.stdout.strip() else "refused"
    return None if answer == "refused" else float(answer)


@contextlib.contextmanager
def idle_sockets(host: str, port: int, count: int) -> Iterator[None]:
    held = []
    for _ in range(count):
        with contextlib.suppress(OSError):
            held.append(socket.create_connection((host, port), timeout=2, source_address=(ATTACKER[0], 0)))
    try:
        yield
    finally:
        for sock in held:
            sock.close()


@contextlib.contextmanager
def in_four_threads(each_second: Callable[[], None]) -> Iterator[None]:
    """`each_second()` over and over in four threads, at most once a second each, until the block ends."""
    stop = threading.Event()

    def loop() -> None:
        while not stop.is_set():
            started = time.monotonic()
            each_second()
            stop.wait(max(0.0, 1.0 - (time.monotonic() - started)))

    threads = [threading.Thread(target=loop, daemon=True) for _ in range(4)]
    for thread in threads:
        thread.start()
    try:
        yield
    finally:
        stop.set()
        for thread in threads:
            thread.join()


def reconnecting_sockets(host: str, port: int, count: int) -> contextlib.AbstractContextManager[None]:
    """`count` sockets from four threads, each closed and opened again every second."""

    def each_second() -> None:
        opened = []
        for _ in range(count // 4):
            with contextlib.suppress(OSError):
                opened.append(socket.create_connection((host, port), timeout=1, source_address=(ATTACKER[0], 0)))
        time.sleep(0.9)
        for sock in opened:
            sock.close()

    return in_four_threads(each_second)


def hellos_then_gone(host: str, port: int, count: int) -> contextlib.AbstractContextManager[None]:
    """`count` // 4 a second from each of four threads: a real ClientHello (Python's TLS client), then a hang-up."""
    import ssl

    context = ssl.create_default_context()
    context.check_hostname, context.verify_mode = False, ssl.CERT_NONE

    def each_second() -> None:
        for _ in range(count // 4):
            with (
                contextlib.suppress(OSError),
                socket.create_connection((host, port), timeout=1, source_address=(ATTACKER[0], 0)) as raw,
            ):
                raw.setblocking(False)
                tls = context.wrap_socket(raw, do_handshake_on_connect=False, server_hostname="localhost")
                with contextlib.suppress(ssl.SSLWantReadError):
                    tls.do_handshake()  # sends the ClientHello; the answer is never read
                time.sleep(0.005)

    return in_four_threads(each_second)


def slow_hello(host: str, port: int, limit_s: float = 15.0) -> float | None:
    """Seconds until a ClientHello sent a byte a second is cut, or None where it was not within `limit_s`."""
    start = time.monotonic()
    with socket.create_connection((host, port), timeout=2, source_address=(ATTACKER[0], 0)) as sock:
        for byte in HELLO:
            if time.monotonic() - start > limit_s:
                return None
            try:
                sock.sendall(bytes([byte]))
                sock.settimeout(1.0)
                if sock.recv(1) == b"":
                    return time.monotonic() - start
            except TimeoutError:
                continue
            except OSError:
                return time.monotonic() - start
    return None


def close_wait(pid: int) -> int:
    """Sockets of process `pid` in CLOSE-WAIT."""
    listing = subprocess.run(["ss", "-tanp"], capture_output=True, text=True).stdout
    return sum(1 for line in listing.splitlines() if "CLOSE-WAIT" in line and f"pid={pid}," in line)


def scenario(endpoint: str, flood: Callable[[], contextlib.AbstractContextManager[None]], pid: int) -> dict:
    outcomes: dict[str, float | None] = {}
    start = time.monotonic()
    with flood():
        for at in JOINS_DURING:
            time.sleep(max(0.0, at - (time.monotonic() - start)))
            outcomes[f"during {at:g} s"] = join(endpoint)
    ended = time.monotonic()
    for at in JOINS_AFTER:
        time.sleep(max(0.0, at - (time.monotonic() - ended)))
        outcomes[f"after {at:g} s"] = join(endpoint)
    outcomes["close-wait after"] = close_wait(pid)
    return outcomes


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sockets", type=int, default=300)
    parser.add_argument("--hellos", type=int, default=100, help="ClientHellos then hang-ups a second")
    parser.add_argument("--via", default="direct,guard")
    parser.add_argument("--json", type=Path, default=Path("bench/results/router_flood.json"))
    parser.add_argument("--attacker", default=ATTACKER[0], help="the floods' source address")
    args = parser.parse_args()
    ATTACKER[0] = args.attacker
    results: dict[str, object] = {}
    for via in args.via.split(","):
        with bus.router(guard=via == "guard") as (endpoint, processes):
            host, port = endpoint.split("/", 1)[1].rsplit(":", 1)
            router_pid = processes[0].pid
            print(f"{via}: the router at {endpoint} (pid {router_pid})", flush=True)
            assert join(endpoint) is not None, "no session joins before any flood"
            address = (host, int(port))
            floods = {
                "idle": lambda address=address: idle_sockets(*address, args.sockets),
                "reconnect": lambda address=address: reconnecting_sockets(*address, args.sockets),
                "hello then gone": lambda address=address: hellos_then_gone(*address, args.hellos),
            }
            for name, flood in floods.items():
                outcome = scenario(endpoint, flood, router_pid)
                results[f"{via} {name}"] = outcome
                shown = ", ".join(
                    f"{key}: {'refused' if value is None else f'{value:.2f}'}" for key, value in outcome.items()
                )
                print(f"  {name} x {args.sockets}: {shown}", flush=True)
            cut = slow_hello(host, int(port))
            results[f"{via} slow hello cut after s"] = cut
            print(f"  a ClientHello a byte a second: {'not cut in 15 s' if cut is None else f'cut after {cut:.1f} s'}")
    save_results(args.json, sockets=args.sockets, **{key.replace(" ", "_"): value for key, value in results.items()})


if __name__ == "__main__":
    main()
