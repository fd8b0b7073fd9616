"""Zenoh sessions as LinguaFluid opens them: explicit endpoints, multicast scouting off unless asked for."""

from __future__ import annotations

import json
import os

import zenoh

ENV_CONNECT = "LF_ZENOH_CONNECT"  # comma list of endpoints, e.g. tcp/router:7447
ENV_LISTEN = "LF_ZENOH_LISTEN"
ENV_MODE = "LF_ZENOH_MODE"


def _split(value: str | None) -> list[str]:
    return [part.strip() for part in (value or "").split(",") if part.strip()]


def zenoh_config(
    *,
    connect: list[str] | None = None,
    listen: list[str] | None = None,
    mode: str | None = None,
    multicast_scouting: bool = False,
) -> zenoh.Config:
    """Endpoints from the arguments, else from LF_ZENOH_CONNECT / LF_ZENOH_LISTEN / LF_ZENOH_MODE."""
    connect = connect if connect else _split(os.environ.get(ENV_CONNECT))
    listen = listen if listen else _split(os.environ.get(ENV_LISTEN))
    mode = mode or os.environ.get(ENV_MODE) or "peer"
    if mode not in ("peer", "client", "router"):
        raise ValueError(f"zenoh mode must be peer, client or router, not {mode!r}")
    config = zenoh.Config()
    config.insert_json5("mode", json.dumps(mode))
    config.insert_json5("connect/endpoints", json.dumps(connect))
    config.insert_json5("listen/endpoints", json.dumps(listen))
    config.insert_json5("scouting/multicast/enabled", json.dumps(multicast_scouting))
    return config


def open_session(**options: object) -> zenoh.Session:
    return zenoh.open(zenoh_config(**options))  # type: ignore[arg-type]
