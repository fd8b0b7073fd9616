"""The embedder's core: embed texts, score sentences and states for a named caller. No request is read here: the
routes translate HTTP into these calls (the caller's identity, `client`, passed in explicitly) and their results
back. Failures are `ApiError`s, the service's error contract (status, type, message), which `errors.py` writes.
"""

from __future__ import annotations

import logging

import numpy as np
from linguafluid.embedder.batching import QueueFullError
from linguafluid.embedder.bodies import CheckedStates
from linguafluid.embedder.budget import BudgetExceededError, retry_after_header
from linguafluid.embedder.errors import ApiError
from linguafluid.embedder.runtime import ModelRuntime
from linguafluid.embedder.settings import EmbedderSettings
from linguafluid.embedder.specs import RegisteredSpec
from linguafluid.spec import RewardSpec, RewardTransform, TemplateError, TransformError
from linguafluid.spec.weighted import PART_SEPARATOR, weighted_sum

log = logging.getLogger("linguafluid.embedder")


def check_texts(settings: EmbedderSettings, texts: list[str], field: str) -> None:
    """422 for an empty, unencodable or too long text, 413 for too many, each naming `field` and the index."""
    if len(texts) > settings.max_texts:
        raise ApiError(413, "payload_too_large", f"{field}: {len(texts)} texts, limit {settings.max_texts}")
    for index, text in enumerate(texts):
        if not text.strip():
            raise ApiError(422, "invalid_request", f"{field}[{index}]: empty text")
        if not text.isascii() and not _is_unicode(text):
            raise ApiError(
                422, "invalid_request", f"{field}[{index}]: not valid Unicode (a lone surrogate such as \\ud800)"
            )
        if len(text) > settings.max_chars:
            raise ApiError(
                422,
                "invalid_request",
                f"{field}[{index}]: {len(text)} characters, limit {settings.max_chars}",
            )


def _is_unicode(text: str) -> bool:
    """Whether a text encodes as UTF-8: JSON's \\ud800 escapes decode to lone surrogates, which no tokenizer takes."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


async def embed_texts(runtime: ModelRuntime, texts: list[str], client: str) -> tuple[np.ndarray, list[bool]]:
    """`runtime.embed` for `client`, with overload and encoder failures turned into honest HTTP errors."""
    try:
        return await runtime.embed(texts, client)
    except QueueFullError as error:
        raise ApiError(429, "overloaded", str(error), headers={"Retry-After": "1"}) from error
    except BudgetExceededError as error:
        headers = {"Retry-After": retry_after_header(error.retry_after)}
        raise ApiError(429, "overloaded", str(error), headers=headers) from error
    except Exception as error:
        log.exception("encoder failure on model %s", runtime.name)
        raise ApiError(503, "encoder_failed", f"model {runtime.name} failed: {type(error).__name__}") from error


async def score_sentences(
    runtime: ModelRuntime, goal: str, sentences: list[str], transform: RewardTransform, client: str
) -> tuple[np.ndarray, list[bool]]:
    """The transform's reward of each sentence, and whether its vector came from a cache. One pass embeds the
    goal, the transform's anchors and each distinct sentence once (their vectors are cached like any text)."""
    distinct = list(dict.fromkeys(sentences))
    head = 1 + len(transform.anchors)
    vectors, cached = await embed_texts(runtime, [goal, *transform.anchors, *distinct], client)
    try:
        scores = transform.apply(vectors[0], vectors[1:head], vectors[head:])
    except TransformError as error:
        raise ApiError(422, "invalid_request", f"transform: {error}") from error
    row = {sentence: i for i, sentence in enumerate(distinct)}
    rows = [row[sentence] for sentence in sentences]
    return scores[rows], [cached[head + i] for i in rows]


async def score_states(
    runtime: ModelRuntime,
    settings: EmbedderSettings,
    entry: RegisteredSpec,
    states: CheckedStates,
    client: str,
) -> tuple[np.ndarray, list[str]]:
    """The spec's reward and sentence of each (checked) state, for `client`; 422 naming the row for a state its
    template cannot describe or whose sentence breaks the text limits. A weighted spec's reward is its parts'
    weighted sum (`weighted_sum`), its sentence the parts' joined (`PART_SEPARATOR`)."""
    if entry.parts:
        scored = [await score_states(runtime, settings, part, states, client) for part in entry.parts]
        rewards = weighted_sum(entry.weights, [part_rewards for part_rewards, _ in scored])
        return rewards, [PART_SEPARATOR.join(texts) for texts in zip(*(texts for _, texts in scored), strict=True)]
    spec = entry.spec
    assert isinstance(spec, RewardSpec) and entry.transform is not None  # a plain spec: RegisteredSpec.of builds both
    try:
        sentences = entry.template.describe_many(states.observations, states.infos, states.actions)
    except TemplateError as error:
        raise ApiError(422, "invalid_request", f"observations[{error.row}]: {error}") from error
    try:  # each distinct sentence once (a labelled template writes a few dozen); the full list to name the row
        check_texts(settings, list(dict.fromkeys(sentences)), "sentences")
    except ApiError:
        check_texts(settings, sentences, "sentences")
        raise
    rewards, _ = await score_sentences(runtime, spec.goal, sentences, entry.transform, client)
    return rewards, sentences
