"""The embedder over HTTP, on one URL or several replicas: retries, back-off and failover, for `RewardClient`.

Connection failures, 429, 503 and answers that do not come in time are retried with exponential back-off for up to
`retry_for_s` seconds, then `EmbedderUnavailableError` says so; any other refusal raises `RewardRequestError` at
once with the service's message. With several replicas, a request that one cannot answer goes to the next at once,
and later requests stay with the one that answered; a pause comes only once every replica has failed it. A 404
`spec_not_found` is handed to `on_unknown_spec` (the client registers the spec again there), then sent again.
"""

from __future__ import annotations

import json
import logging
import os
import time
from collections.abc import Callable, Sequence
from typing import Any

import httpx

log = logging.getLogger("linguafluid.client")

DEFAULT_URL = "http://127.0.0.1:8100"
JSON = {"content-type": "application/json"}


class EmbedderUnavailableError(RuntimeError):
    """The embedder did not answer within the retry budget."""


class RewardRequestError(RuntimeError):
    """The embedder refused a request (bad input, unknown model or spec...): its status and message."""

    def __init__(self, message: str, status: int | None = None) -> None:
        super().__init__(message)
        self.status = status


def replica_urls(url: str | Sequence[str] | None) -> list[str]:
    """The embedder URLs a client may use, in order: a list, or one string with commas between replicas; default
    $LF_EMBEDDER_URL (which may list several the same way), then http://127.0.0.1:8100."""
    if url is None or url == "":
        url = os.environ.get("LF_EMBEDDER_URL") or DEFAULT_URL
    parts = url.split(",") if isinstance(url, str) else list(url)
    urls = list(dict.fromkeys(part.strip().rstrip("/") for part in parts if part.strip()))
    if not urls:
        raise ValueError(f"no embedder URL in {url!r}")
    return urls


class Replicas:
    def __init__(
        self,
        urls: list[str],
        *,
        api_key: str | None,
        timeout_s: float,
        retry_for_s: float,
        on_unknown_spec: Callable[[str], bool],
    ) -> None:
        headers = {"Authorization": f"Bearer {api_key}"} if api_key else {}
        self.urls = urls
        self.timeout_s = timeout_s
        self.retry_for_s = retry_for_s
        self._on_unknown_spec = on_unknown_spec
        self._clients = [httpx.Client(base_url=url, timeout=timeout_s, headers=headers) for url in urls]
        self._current = 0  # the replica requests go to, until it fails to answer one
        self.failovers = 0  # requests moved to another replica

    @property
    def url(self) -> str:
        return self.urls[self._current]

    def close(self) -> None:
        for client in self._clients:
            client.close()

    def request(self, method: str, path: str, body: dict[str, Any] | None, ok: tuple[int, ...]) -> bytes:
        deadline = time.monotonic() + self.retry_for_s
        delay = 0.1
        failed_in_a_row = 0  # replicas that failed this request since the last pause
        registered_again = 0
        while True:
            answered_late = False
            asked_to_wait = 0.0  # a 429's Retry-After: the seconds this client's budget of texts needs
            try:
                # json.dumps keeps NaN as NaN (httpx's json= refuses it): the service answers which row it is in
                content = json.dumps(body).encode() if body is not None else None
                headers = JSON if body is not None else None
                response = self._clients[self._current].request(method, path, content=content, headers=headers)
            except httpx.ReadTimeout:
                # it took the request and is still at it: a retry joins the same work (the embedder shares texts in
                # flight), so the cure is a longer timeout, not a running embedder
                answered_late = True
                problem = f"no answer within {self.timeout_s:g}s"
            except httpx.TransportError as error:
                problem = f"{type(error).__name__}: {error}"
            else:
                if response.status_code in ok:
                    return response.content
                if registered_again <= len(self.urls) and self._registered_again(path, response):
                    registered_again += 1
                    continue
                if response.status_code not in (429, 503):
                    raise RewardRequestError(
                        f"embedder at {self.url} refused {path}: {response.status_code} {response.text[:500]}",
                        status=response.status_code,
                    )
                problem = f"HTTP {response.status_code}: {response.text[:200]}"
                asked_to_wait = _retry_after(response)
            failed_in_a_row += 1
            if len(self.urls) > 1:
                failed = self.url
                self._current = (self._current + 1) % len(self.urls)
                self.failovers += 1
                log.warning("embedder at %s not answering (%s); trying %s", failed, problem, self.url)
                if failed_in_a_row < len(self.urls):
                    continue  # the next replica at once
            failed_in_a_row = 0
            delay = max(delay, asked_to_wait)
            if time.monotonic() + delay > deadline:
                raise self._unavailable(path, problem, answered_late)
            log.warning("embedder not answering (%s); retrying in %.1fs", problem, delay)
            time.sleep(delay)
            delay = min(delay * 2, 5.0)

    def _registered_again(self, path: str, response: httpx.Response) -> bool:
        """Whether `response` is a replica not knowing the spec `path` names, and the client registered it there."""
        if response.status_code != 404 or not path.startswith("/v1/specs/"):
            return False
        try:
            kind = response.json()["error"]["type"]
        except (ValueError, KeyError, TypeError):
            return False
        spec_id = path.removeprefix("/v1/specs/").split("/")[0].split("?")[0]
        return kind == "spec_not_found" and self._on_unknown_spec(spec_id)

    def _unavailable(self, path: str, problem: str, answered_late: bool) -> EmbedderUnavailableError:
        where = f"at {self.url}" if len(self.urls) == 1 else f"(any of {', '.join(self.urls)})"
        if answered_late:
            return EmbedderUnavailableError(
                f"embedder {where} took {path} but gave no answer within {self.timeout_s:g}s, for "
                f"{self.retry_for_s:.0f}s of tries: a large request on a slow CPU needs a longer timeout_s "
                "(RewardClient(timeout_s=...), or the config's embedder timeout_s)"
            )
        return EmbedderUnavailableError(
            f"embedder {where} unavailable for {self.retry_for_s:.0f}s (last: {problem}); "
            "is it running? (linguafluid embedder)"
        )


def _retry_after(response: httpx.Response) -> float:
    """A Retry-After in seconds (at most a minute), or 0 where the answer has none that reads as one."""
    try:
        return min(max(float(response.headers.get("retry-after", "0")), 0.0), 60.0)
    except ValueError:
        return 0.0
