"""uvicorn as the embedder and the dashboard run it: with a bound on how long a request's head may take.

uvicorn closes a keep-alive connection that stays idle after a response (`timeout_keep_alive`), but nothing bounds
a connection before its first request's headers are in, nor a head that trickles in a byte at a time: 300 sockets
that connect and send nothing stay open for good. `BoundedHttpToolsProtocol` (uvicorn's own httptools protocol)
closes a connection whose request head is not complete `HEADER_TIMEOUT_S` after it connected or after its last
response, as a reverse proxy's header timeout would (nginx's client_header_timeout, 60 s by default).
"""

from __future__ import annotations

import asyncio
from typing import Any

import uvicorn
from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol

HEADER_TIMEOUT_S = 10.0  # a request's head takes milliseconds, a few hundred over a slow link


class BoundedHttpToolsProtocol(HttpToolsProtocol):
    header_timeout_s = HEADER_TIMEOUT_S
    _head_deadline: asyncio.TimerHandle | None = None

    # (uvicorn's own signature, narrower than asyncio's BaseProtocol: it serves stream transports only)
    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._await_head()

    def on_headers_complete(self) -> None:
        self._head_arrived()
        super().on_headers_complete()

    def on_response_complete(self) -> None:
        super().on_response_complete()
        if not self.transport.is_closing():
            self._await_head()  # the next request's head, on a kept-alive connection

    def connection_lost(self, exc: Exception | None) -> None:
        self._head_arrived()
        super().connection_lost(exc)

    def _await_head(self) -> None:
        self._head_arrived()
        self._head_deadline = self.loop.call_later(self.header_timeout_s, self._head_too_slow)

    def _head_arrived(self) -> None:
        if self._head_deadline is not None:
            self._head_deadline.cancel()
            self._head_deadline = None

    def _head_too_slow(self) -> None:
        self._head_deadline = None
        if not self.transport.is_closing():
            self.transport.close()


def serve(app: Any, host: str, port: int, **options: Any) -> None:
    """`uvicorn.run` with the bounded protocol."""
    uvicorn.run(app, host=host, port=port, http=BoundedHttpToolsProtocol, **options)
