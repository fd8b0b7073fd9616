"""The dashboard's key, between real processes: a dashboard started with LF_DASHBOARD_API_KEY_FILE answers only
requests that carry its key (a bearer, or the cookie that `/?key=` sets), a real browser gets in through `/?key=`
and sees the live worker, and a dashboard asked to serve beyond loopback with no key refuses to start."""

from __future__ import annotations

import os
import subprocess
import sys

import httpx
import pytest
from linguafluid.dashboard.access import COOKIE, SESSION_SECONDS
from playwright.sync_api import sync_playwright

from tests.conftest import wait_until
from tests.dashboard.services import stepping, topology
from tests.dashboard.test_browser import WAIT_MS, chromium

KEY = "k3y-for-the-dashboard-tests_0123456789"


@pytest.fixture(scope="module")
def keyed(tmp_path_factory: pytest.TempPathFactory):
    key_file = tmp_path_factory.mktemp("dashboard-key") / "dashboard.key"
    key_file.write_text(KEY + "\n")
    with topology({"LF_DASHBOARD_API_KEY_FILE": str(key_file)}) as stack:
        yield stack


@pytest.mark.parametrize("path", ["/", "/api/state", "/events", "/frames/w", "/static/plotly.min.js"])
def test_every_path_but_health_needs_the_key(keyed, path: str) -> None:
    refused = httpx.get(keyed.url + path, timeout=5)
    assert refused.status_code == 401 and "needs its key" in refused.text
    assert "frame-ancestors 'none'" in refused.headers["content-security-policy"]
    wrong = httpx.get(keyed.url + path, headers={"Authorization": "Bearer not-the-key"}, timeout=5)
    assert wrong.status_code == 401
    assert httpx.get(f"{keyed.url}/health", timeout=5).status_code == 200


def test_a_bearer_key_gets_in(keyed) -> None:
    answer = httpx.get(f"{keyed.url}/api/state", headers={"Authorization": f"Bearer {KEY}"}, timeout=5)
    assert answer.status_code == 200 and "workers" in answer.json()


def _session(keyed) -> dict[str, str]:
    """The session cookie `/?key=` sets, as httpx sends cookies."""
    exchange = httpx.get(f"{keyed.url}/?key={KEY}", timeout=5)
    name, _, rest = exchange.headers["set-cookie"].partition("=")
    return {name: rest.split(";")[0]}


def test_the_key_in_the_address_becomes_a_strict_session_cookie_that_is_not_the_key(keyed) -> None:
    assert httpx.get(f"{keyed.url}/?key=wrong", timeout=5).status_code == 401
    exchange = httpx.get(f"{keyed.url}/?key={KEY}&view=runs", timeout=5)
    assert exchange.status_code == 303 and exchange.headers["location"] == "/?view=runs"  # the key leaves the address
    cookie = exchange.headers["set-cookie"]
    name, _, rest = cookie.partition("=")
    session = rest.split(";")[0]
    port = keyed.url.rsplit(":", 1)[1]
    assert name == f"{COOKIE}_{port}" and KEY not in cookie and len(session) >= 43  # 256 random bits
    assert "HttpOnly" in cookie and "SameSite=Strict" in cookie and f"Max-Age={SESSION_SECONDS}" in cookie
    page = httpx.get(f"{keyed.url}/", cookies={name: session}, timeout=5)
    assert page.status_code == 200 and "<html" in page.text.lower()
    assert _session(keyed)[name] != session  # each exchange its own session
    # the key itself, a made-up session, or ours under another port's name do not get in
    for refused in ({name: KEY}, {name: session[:-2] + "xx"}, {f"{COOKIE}_1": session}):
        assert httpx.get(f"{keyed.url}/api/state", cookies=refused, timeout=5).status_code == 401, refused
    # another local app's odd cookie beside ours (cookies are per host, not per port) does not hide ours
    odd = {"cookie": f'other app="a b; {name}={session}; x'}
    assert httpx.get(f"{keyed.url}/api/state", headers=odd, timeout=5).status_code == 200


def test_a_browser_gets_in_once_and_sees_the_live_worker(keyed) -> None:
    """The cookie carries the page's event stream and its frames: the worker shows up, stepping, with a picture."""
    keyed.start_worker("w-keyed")
    try:
        wait_until(
            lambda: any(
                w["worker"] == "w-keyed"
                for w in httpx.get(f"{keyed.url}/api/state", cookies=_session(keyed), timeout=5).json()["workers"]
            ),
            60,
            "the worker on the dashboard",
        )
        with stepping(keyed.router), sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=chromium(), args=["--no-sandbox"])
            try:
                page = browser.new_page()
                page.goto(f"{keyed.url}/?key={KEY}")
                assert page.url == f"{keyed.url}/"
                worker = '[data-worker="w-keyed"]'
                page.wait_for_function(f"() => +document.querySelector('{worker}')?.dataset.steps > 0", timeout=WAIT_MS)
                page.wait_for_function(
                    f"() => document.querySelector('{worker} img')?.naturalWidth > 0", timeout=WAIT_MS
                )
                # another browser without the cookie is refused
                other = browser.new_context().new_page()
                assert other.goto(keyed.url).status == 401
            finally:
                browser.close()
    finally:
        keyed.stop_worker("w-keyed")


def test_serving_beyond_loopback_without_a_key_is_refused() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "linguafluid.dashboard", "--host", "0.0.0.0"],
        capture_output=True,
        text=True,
        timeout=60,
        env={**os.environ, "LF_DASHBOARD_API_KEY": "", "LF_DASHBOARD_API_KEY_FILE": "", "LF_DASHBOARD_ALLOW_OPEN": ""},
    )
    assert result.returncode == 2 and "refusing to serve 0.0.0.0 with no key" in result.stderr


def test_sockets_that_never_finish_a_request_head_are_closed(keyed) -> None:
    """300 sockets, half silent and half trickling a head that never ends: the server answers others meanwhile
    and closes all 300 once HEADER_TIMEOUT_S has passed (uvicorn alone keeps them open for good)."""
    import socket
    import time

    from linguafluid.http_server import HEADER_TIMEOUT_S

    host, port = keyed.url.removeprefix("http://").rsplit(":", 1)
    held = [socket.create_connection((host, int(port)), timeout=5) for _ in range(300)]
    try:
        for sock in held[::2]:
            sock.sendall(b"GET / HTTP/1.1\r\nHost: x\r\n")  # no blank line: the head never ends
        assert httpx.get(f"{keyed.url}/health", timeout=5).status_code == 200
        time.sleep(HEADER_TIMEOUT_S + 2.0)
        closed = 0
        for sock in held:
            sock.settimeout(5.0)
            try:
                closed += sock.recv(1) == b""
            except ConnectionResetError:
                closed += 1
        assert closed == 300
    finally:
        for sock in held:
            sock.close()


def test_sessions_end_after_their_time_and_the_oldest_goes_beyond_the_cap(monkeypatch: pytest.MonkeyPatch) -> None:
    from linguafluid.dashboard import access

    monkeypatch.setattr(access, "MAX_SESSIONS", 3)
    gate = access.KeyRequired(app=None, key=KEY)  # type: ignore[arg-type]  (the sessions alone)
    sessions = [gate._new_session() for _ in range(4)]
    assert [gate._in_session(s) for s in sessions] == [False, True, True, True]
    now = access.time.monotonic()
    monkeypatch.setattr(access.time, "monotonic", lambda: now + access.SESSION_SECONDS + 1)
    assert not gate._in_session(sessions[-1]) and len(gate._sessions) == 2
