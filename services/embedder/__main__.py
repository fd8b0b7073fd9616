"""`python -m linguafluid.embedder [--port 9000 --models all-MiniLM-L6-v2 ...]`: serve the embedder with uvicorn.

Every setting is an `LF_EMBEDDER_*` environment variable and, with the same name in kebab case, a flag; a flag
wins over the environment. Unknown arguments are refused. The API key is the exception: a flag would put it on the
command line, which every user of the machine can read (ps), so it comes from LF_EMBEDDER_API_KEY or the file that
LF_EMBEDDER_API_KEY_FILE names only.
"""

from __future__ import annotations

import argparse
import logging

from linguafluid.embedder.app import create_app
from linguafluid.embedder.cache import StoreOpenError
from linguafluid.embedder.settings import EmbedderSettings
from linguafluid.http_server import serve
from pydantic import ValidationError

NO_FLAG = frozenset({"api_key"})  # secrets: the environment or a file only, never argv


def parse_settings(argv: list[str] | None = None) -> EmbedderSettings:
    # no abbreviations: `--api-key` must not pass for `--api-keys-file` (there is no flag that takes a key)
    parser = argparse.ArgumentParser(
        prog="python -m linguafluid.embedder", description=__doc__.splitlines()[0], allow_abbrev=False
    )
    for name, field in EmbedderSettings.model_fields.items():
        if name in NO_FLAG:
            continue
        parser.add_argument(
            f"--{name.replace('_', '-')}",
            dest=name,
            default=None,
            metavar=name.upper(),
            help=f"{field.description or ''} (env LF_EMBEDDER_{name.upper()})".strip(),
        )
    given = {name: value for name, value in vars(parser.parse_args(argv)).items() if value is not None}
    try:
        return EmbedderSettings(**given)
    except ValidationError as error:
        problems = "; ".join(f"--{'.'.join(map(str, e['loc'])).replace('_', '-')}: {e['msg']}" for e in error.errors())
        parser.error(problems)
        raise  # unreachable: parser.error exits
    except ValueError as error:  # a secret's file that cannot be read
        parser.error(str(error))
        raise


def main(argv: list[str] | None = None) -> None:
    settings = parse_settings(argv)
    if settings.open_to_the_network and not settings.allow_open:
        raise SystemExit(
            f"linguafluid embedder: refusing to serve {settings.host} without an API key: anyone who reaches it could "
            "use it. Set LF_EMBEDDER_API_KEY (or LF_EMBEDDER_API_KEY_FILE), bind 127.0.0.1, or set "
            "LF_EMBEDDER_ALLOW_OPEN=true to serve it open."
        )
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    try:
        app = create_app(settings)
    except StoreOpenError as error:  # a setting to fix, not a crash to read: one line, and exit status 1
        raise SystemExit(f"linguafluid embedder: {error}") from None
    keys = len(settings.api_keys())
    access = f"an API key required ({keys} known)" if keys else "no API key: open to whoever reaches it"
    logging.getLogger("linguafluid.embedder").info("serving %s:%d (%s)", settings.host, settings.port, access)
    serve(app, settings.host, settings.port, log_level="info", access_log=False)


if __name__ == "__main__":
    main()
