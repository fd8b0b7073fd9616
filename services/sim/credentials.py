"""Moved to `linguafluid.bus.credentials`; this name (and `python -m linguafluid.sim.credentials`) keeps working."""

from linguafluid.bus.credentials import (  # noqa: F401
    FILES,
    KEYS,
    PASSWORD_FILES,
    ROLES,
    access_control,
    default_directory,
    ensure_credentials,
    main,
    router_auth,
    write_credentials,
)

if __name__ == "__main__":
    main()
