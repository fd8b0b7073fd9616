"""Fuzz: schemathesis generates requests from the service's own `/openapi.json` (valid and invalid ones) and sends
them over real HTTP to `python -m linguafluid.embedder`; every default check must hold: no server error, every
status documented, responses matching their schema, schema-valid data accepted and invalid data rejected."""

from __future__ import annotations

from pathlib import Path

import pytest
import schemathesis
from hypothesis import HealthCheck, given, settings
from linguafluid.local import EmbedderProcess

EXAMPLES = 40  # per operation: enough for each check to see positive and negative cases, a minute in all


def fuzz_operation(operation: schemathesis.APIOperation) -> str | None:
    """Run the generated cases of one operation; returns the failure report or None."""

    @given(case=operation.as_strategy())
    @settings(max_examples=EXAMPLES, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    def check(case: schemathesis.Case) -> None:
        case.call_and_validate(timeout=120)

    try:
        check()
    except Exception as failure:  # schemathesis' FailureGroup and hypothesis' errors alike: report, go on
        return f"{operation.label}: {failure}"
    return None


@pytest.mark.timeout(1200)
def test_generated_requests_meet_the_openapi_schema(tmp_path: Path) -> None:
    service = EmbedderProcess("all-MiniLM-L6-v2", cache_dir=str(tmp_path / "cache"), max_texts="16", max_chars="200")
    url = service.start(180)
    try:
        schema = schemathesis.openapi.from_url(f"{url}/openapi.json")
        operations = [result.ok() for result in schema.get_all_operations()]
        failures = [report for report in map(fuzz_operation, operations) if report]
    finally:
        service.stop()
    assert {op.label for op in operations} >= {"POST /reward", "POST /embed", "POST /v1/embeddings", "GET /ready"}
    assert not failures, "\n\n".join(failures)
