"""Moved to `linguafluid.bus.router`; `python -m linguafluid.sim.router` keeps working."""

from linguafluid.bus.router import main

if __name__ == "__main__":
    main()
