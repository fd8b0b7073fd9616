"""Moved to `linguafluid.bus.session`; this name keeps working."""

from linguafluid.bus.session import (  # noqa: F401
    ACCEPT_PENDING,
    ACCEPT_TIMEOUT_MS,
    MAX_MESSAGE_BYTES,
    WAIT_BEFORE_DROP_US,
    discover_workers,
    open_session,
    zenoh_config,
)
