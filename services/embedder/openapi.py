"""The OpenAPI schema says what the service enforces: the configured text limits on every text field of a request
(1 to `max_texts` items, `max_chars` characters, at least one non-blank character), which pydantic alone cannot know."""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi
from linguafluid.embedder.settings import EmbedderSettings

# request model -> its text fields
TEXT_FIELDS = {
    "RewardRequest": ("goal", "descriptions"),
    "EmbedRequest": ("texts",),
    "OpenAIEmbeddingsRequest": ("input",),
}


def _not_blank_pattern() -> str:
    """A character class of every character that is not whitespace by Python's `str.isspace` (what the service's
    blank check strips), spelled as explicit \\u escapes: ECMA-262 regexes (JSON Schema's dialect) and Python's
    agree on those, whereas their `\\S` differ (ECMA's `\\s` lacks U+001C-U+001F and U+0085)."""
    spaces = [code for code in range(0x110000) if chr(code).isspace()]
    ranges: list[list[int]] = []
    for code in spaces:
        if ranges and ranges[-1][1] == code - 1:
            ranges[-1][1] = code
        else:
            ranges.append([code, code])
    spelled = "".join(f"\\u{a:04x}" if a == b else f"\\u{a:04x}-\\u{b:04x}" for a, b in ranges)
    return f"[^{spelled}]"


NOT_BLANK = _not_blank_pattern()


def _limit_texts(schema: dict[str, Any], settings: EmbedderSettings) -> None:
    """In place: strings get maxLength and a not-blank pattern, arrays of strings maxItems too."""
    for option in schema.get("anyOf", []):
        _limit_texts(option, settings)
    if schema.get("type") == "string":
        schema.update(maxLength=settings.max_chars, pattern=NOT_BLANK, minLength=1)
    elif schema.get("type") == "array":
        schema.update(maxItems=settings.max_texts, minItems=1)  # an empty list is refused (422)
        _limit_texts(schema.get("items", {}), settings)


def _limit_dimensions(schema: dict[str, Any], dims: list[int]) -> None:
    """OpenAI's `dimensions` is at most the model's size; with several models the smallest bounds every request."""
    for option in schema.get("anyOf", []):
        if option.get("type") == "integer":
            option["maximum"] = min(dims)


def install_openapi(app: FastAPI, settings: EmbedderSettings) -> None:
    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            schema = get_openapi(title=app.title, version=app.version, summary=app.summary, routes=app.routes)
            components = schema.get("components", {}).get("schemas", {})
            for model, fields in TEXT_FIELDS.items():
                for field in fields:
                    _limit_texts(components[model]["properties"][field], settings)
            state = getattr(app.state, "embedder", None)
            if state is None or not state.ready:
                return schema  # the model sizes are known once loaded: keep this one uncached
            _limit_dimensions(
                components["OpenAIEmbeddingsRequest"]["properties"]["dimensions"],
                [runtime.dim for runtime in state.runtimes.values()],
            )
            app.openapi_schema = schema
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]  # FastAPI's documented way to customise the schema
