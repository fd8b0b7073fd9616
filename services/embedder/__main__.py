"""`python -m linguafluid.embedder`: serve the embedder with uvicorn (settings from `LF_EMBEDDER_*`)."""

from __future__ import annotations

import logging

import uvicorn
from linguafluid.embedder.app import create_app
from linguafluid.embedder.settings import EmbedderSettings


def main() -> None:
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    settings = EmbedderSettings()
    uvicorn.run(create_app(settings), host=settings.host, port=settings.port, log_level="info", access_log=False)


if __name__ == "__main__":
    main()
