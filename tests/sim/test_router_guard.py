"""The router behind its guard (`linguafluid router --guard`: HAProxy in front, as `make run` and docker-compose.yml
run it) holds its port against floods from another address, between real processes: `bench/router_flood.py` floods
a locked router with 300 idle sockets, 300 reconnecting ones and 100 ClientHellos-then-hang-ups a second, from
127.0.0.2, while a trainer joins from 127.0.0.1 at 0.5 s, 6 s and 10 s into each flood and 0.5 s and 5 s after."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def floods(tmp_path_factory: pytest.TempPathFactory) -> dict:
    results = tmp_path_factory.mktemp("flood") / "router_flood.json"
    command = [sys.executable, "bench/router_flood.py", "--via", "guard", "--json", str(results)]
    run = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=400)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-3000:]
    return json.loads(results.read_text())


@pytest.mark.parametrize("flood", ["idle", "reconnect"])
def test_sessions_join_during_and_after_a_flood_of_sockets(floods: dict, flood: str) -> None:
    outcome = floods[f"guard_{flood}"]
    joins = {moment: seconds for moment, seconds in outcome.items() if moment != "close-wait after"}
    assert all(seconds is not None and seconds < 1.0 for seconds in joins.values()), joins
    assert outcome["close-wait after"] == 0


def test_hellos_that_hang_up_cost_the_router_a_few_seconds_at_most(floods: dict) -> None:
    """The first 50 hellos (the guard's allowance per address in 10 s) reach the router, whose TLS listener pauses
    100 ms at each failed handshake (eclipse-zenoh/zenoh#2685): a join in the first seconds may wait them out, none
    after."""
    outcome = floods["guard_hello_then_gone"]
    later = {
        moment: seconds for moment, seconds in outcome.items() if moment not in ("during 0.5 s", "close-wait after")
    }
    assert all(seconds is not None and seconds < 1.0 for seconds in later.values()), later
    assert outcome["close-wait after"] == 0


def test_a_client_hello_sent_a_byte_a_second_is_cut(floods: dict) -> None:
    assert floods["guard_slow_hello_cut_after_s"] is not None and floods["guard_slow_hello_cut_after_s"] < 3.0
