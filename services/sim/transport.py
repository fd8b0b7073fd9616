"""Zenoh sessions as LinguaFluid opens them: explicit endpoints, multicast scouting off unless asked for."""

from __future__ import annotations

import json
import logging
import time
from typing import Any

import zenoh
from linguafluid.settings import ZenohSettings

log = logging.getLogger("linguafluid.sim")


def zenoh_config(
    *,
    connect: list[str] | None = None,
    listen: list[str] | None = None,
    mode: str | None = None,
    multicast_scouting: bool = False,
) -> zenoh.Config:
    """Endpoints from the arguments, else from LF_ZENOH_CONNECT / LF_ZENOH_LISTEN / LF_ZENOH_MODE.

    Default mode: "client" for a session that connects to one endpoint and listens on none (a router, or a single
    worker: a router does not forward between peers, which would have to reach each other directly); "peer" for
    one that listens or connects to several workers directly (a client keeps one connection only).
    """
    settings = ZenohSettings()  # LF_ZENOH_CONNECT / LF_ZENOH_LISTEN / LF_ZENOH_MODE, validated
    connect = connect if connect else settings.connect_endpoints
    listen = listen if listen else settings.listen_endpoints
    mode = mode or settings.mode or ("client" if len(connect) == 1 and not listen else "peer")
    if mode not in ("peer", "client", "router"):
        raise ValueError(f"zenoh mode must be peer, client or router, not {mode!r}")
    config = zenoh.Config()
    config.insert_json5("mode", json.dumps(mode))
    config.insert_json5("connect/endpoints", json.dumps(connect))
    config.insert_json5("listen/endpoints", json.dumps(listen))
    config.insert_json5("scouting/multicast/enabled", json.dumps(multicast_scouting))
    config.insert_json5("connect/retry", json.dumps({"period_init_ms": 100, "period_max_ms": 1000}))
    return config


def open_session(*, wait_s: float = 60.0, **options: Any) -> zenoh.Session:
    """Open a session; a client whose endpoints do not answer yet (its router or workers still starting) retries
    for up to `wait_s` seconds, then raises ConnectionError naming the endpoints."""
    deadline = time.monotonic() + wait_s
    announced = False
    while True:
        try:
            return zenoh.open(zenoh_config(**options))
        except zenoh.ZError as error:
            if "Unable to connect" not in str(error) or time.monotonic() > deadline:
                raise ConnectionError(f"zenoh could not connect: {error}") from None
            if not announced:
                log.info("waiting for zenoh endpoints to answer (%s)", str(error).split("!")[0])
                announced = True
            time.sleep(0.2)
