"""Fuzz: schemathesis generates requests from the service's own `/openapi.json` (valid and invalid ones) and sends
them over real HTTP to `python -m linguafluid.embedder`; every default check must hold: no server error, every
status documented, responses matching their schema, schema-valid data accepted and invalid data rejected.

The reward-spec and proposal routes take templates, quantities and observations whose meaning no JSON schema states
(a template must compile, an observation must have the entries the template reads), and so does a `/reward`
transform (a minmax transform's best anchor must score above its worst): there schema-valid data may get a 422.
Every other check holds there too, and the routes' `{spec_id}` is that of a registered spec, so the scoring path is
fuzzed."""

from __future__ import annotations

from pathlib import Path

import httpx
import pytest
import schemathesis
from hypothesis import HealthCheck, given, settings
from linguafluid.local import EmbedderProcess
from linguafluid.spec import RewardSpec
from schemathesis.checks import positive_data_acceptance

ROOT = Path(__file__).resolve().parents[2]

EXAMPLES = 40  # per operation: enough for each check to see positive and negative cases, a minute in all


def fuzz_operation(operation: schemathesis.APIOperation, spec_id: str) -> str | None:
    """Run the generated cases of one operation; returns the failure report or None."""
    on_specs = operation.path.startswith(("/v1/specs", "/v1/proposals"))

    def semantic(case: schemathesis.Case) -> bool:
        transform = case.body.get("transform") if isinstance(case.body, dict) else None
        return on_specs or (isinstance(transform, dict) and transform.get("kind", "raw") != "raw")

    @given(case=operation.as_strategy())
    @settings(max_examples=EXAMPLES, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    def check(case: schemathesis.Case) -> None:
        if case.path_parameters and "spec_id" in case.path_parameters:
            case.path_parameters["spec_id"] = spec_id
        case.call_and_validate(timeout=120, excluded_checks=[positive_data_acceptance] if semantic(case) else None)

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
        spec = RewardSpec.from_file(ROOT / "configs" / "pendulum.yaml").model_dump(exclude_none=True)
        spec_id = httpx.post(f"{url}/v1/specs", json=spec).json()["id"]
        schema = schemathesis.openapi.from_url(f"{url}/openapi.json")
        operations = [result.ok() for result in schema.get_all_operations()]
        failures = [report for operation in operations if (report := fuzz_operation(operation, spec_id))]
    finally:
        service.stop()
    assert {op.label for op in operations} >= {
        "POST /reward",
        "POST /embed",
        "POST /v1/embeddings",
        "GET /ready",
        "POST /v1/specs",
        "GET /v1/specs/{spec_id}",
        "POST /v1/specs/{spec_id}/rewards",
        "POST /v1/specs/{spec_id}/check",
        "POST /v1/proposals",
    }
    assert not failures, "\n\n".join(failures)
