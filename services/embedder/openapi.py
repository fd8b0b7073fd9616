"""The OpenAPI schema says what the service enforces: the configured text limits on every text field of a request
(`max_texts` items, `max_chars` characters, at least one non-blank character), which pydantic alone cannot know."""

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
NOT_BLANK = r"\S"


def _limit_texts(schema: dict[str, Any], settings: EmbedderSettings) -> None:
    """In place: strings get maxLength and a not-blank pattern, arrays of strings maxItems too."""
    for option in schema.get("anyOf", []):
        _limit_texts(option, settings)
    if schema.get("type") == "string":
        schema.update(maxLength=settings.max_chars, pattern=NOT_BLANK, minLength=1)
    elif schema.get("type") == "array":
        schema["maxItems"] = settings.max_texts
        _limit_texts(schema.get("items", {}), settings)


def install_openapi(app: FastAPI, settings: EmbedderSettings) -> None:
    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            schema = get_openapi(title=app.title, version=app.version, summary=app.summary, routes=app.routes)
            components = schema.get("components", {}).get("schemas", {})
            for model, fields in TEXT_FIELDS.items():
                for field in fields:
                    _limit_texts(components[model]["properties"][field], settings)
            app.openapi_schema = schema
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]
