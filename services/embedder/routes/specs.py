"""Reward specs as a service: register a spec once, then send raw observations and get the rewards that train.

POST /v1/specs                 register {goal, template, transform, model}, or {parts: [{weight, spec}]} (a
                               weighted sum of specs): 201 {id, spec}, or 200 if known
GET  /v1/specs                 the specs this client registered
GET  /v1/specs/{id}            one spec
POST /v1/specs/{id}/rewards    {observations, infos?, actions?} -> {rewards, sentences, model, precision}
POST /v1/specs/{id}/check      sample states + physical rewards -> tau, rho, the lab's checks, a verdict
POST /v1/proposals             quantities, sample states + physical rewards -> ranked candidate specs (proposals.py)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from fastapi import APIRouter, Depends, Path, Query, Request, Response
from linguafluid.embedder.bodies import checked_physical_rewards, checked_states, checked_terminal
from linguafluid.embedder.callers import client_of
from linguafluid.embedder.deps import (
    ERROR_RESPONSES,
    documented_body,
    documented_spec_body,
    get_runtime,
    get_state,
    json_body,
    spec_body,
)
from linguafluid.embedder.errors import ApiError
from linguafluid.embedder.runtime import ModelRuntime
from linguafluid.embedder.scoring import check_texts, score_states
from linguafluid.embedder.specs import QuotaExceededError, RegisteredSpec, RegistryFullError
from linguafluid.embedder.state import EmbedderState
from linguafluid.proto.rest import (
    ErrorResponse,
    SpecCheckRequest,
    SpecCheckResponse,
    SpecListResponse,
    SpecRecord,
    SpecRewardsRequest,
    SpecRewardsResponse,
)
from linguafluid.spec.judging import judge_samples, suggested_shift
from linguafluid.spec.weighted import AnySpec, WeightedSpec, served_by

router = APIRouter(prefix="/v1/specs", tags=["reward specs"])

SpecId = Path(description="a registered spec's id, `rs-` and 24 hex digits", max_length=40)
REGISTER_RESPONSES = {**ERROR_RESPONSES, 507: {"model": ErrorResponse, "description": "the registry is full"}}


def _json(model: SpecRecord | SpecListResponse | SpecRewardsResponse, status: int = 200) -> Response:
    return Response(model.model_dump_json(), status_code=status, media_type="application/json")


def _registered(state: EmbedderState, spec_id: str) -> RegisteredSpec:
    entry = state.specs.get(spec_id)
    if entry is None:
        raise ApiError(404, "spec_not_found", f"no spec {spec_id!r} is registered (POST /v1/specs registers one)")
    return entry


@router.post(
    "",
    status_code=201,
    response_model=SpecRecord,
    responses={**REGISTER_RESPONSES, 200: {"model": SpecRecord, "description": "already registered"}},
    openapi_extra=documented_spec_body(),
)
async def register_spec(request: Request, body: AnySpec = Depends(spec_body)) -> Response:  # noqa: B008
    """A spec, `{goal, template, transform, model}`, or a weighted sum of them, `{parts: [{weight, spec}, ...]}`."""
    state = get_state(request)
    if not state.ready:
        get_runtime(state, None)  # 503 while loading, with the reason
    if body.model is not None and body.model not in state.runtimes:
        raise ApiError(
            422, "invalid_request", f"model: {body.model!r} is not served; served: {', '.join(state.runtimes)}"
        )
    runtime = get_runtime(state, body.model)
    plain = [part.spec for part in body.parts] if isinstance(body, WeightedSpec) else [body]
    for index, part in enumerate(plain):
        where = f"parts[{index}].spec." if isinstance(body, WeightedSpec) else ""
        transform = part.transform.build()
        check_texts(state.settings, [part.goal], f"{where}goal")
        check_texts(state.settings, list(transform.anchors), f"{where}transform")
    spec = served_by(body, runtime.name)  # the id pins the model that scores it
    try:
        entry, new = state.specs.add(spec, client_of(request))
    except QuotaExceededError as error:
        raise ApiError(507, "quota_exceeded", str(error)) from error
    except RegistryFullError as error:
        raise ApiError(507, "registry_full", str(error)) from error
    except OSError as error:
        raise ApiError(503, "store_failed", f"the spec could not be stored: {type(error).__name__}") from error
    return _json(SpecRecord(id=entry.id, spec=entry.spec), 201 if new else 200)


SPECS_PAGE = 100  # specs per page of GET /v1/specs, at most


@router.get("", response_model=SpecListResponse, responses=ERROR_RESPONSES)
async def list_specs(
    request: Request,
    limit: int = Query(SPECS_PAGE, ge=1, le=SPECS_PAGE, description="specs on this page"),
    after: str | None = Query(None, max_length=64, description="the `next` of the page before"),
) -> Response:
    """The specs this client registered, in id order, a page at a time: follow `next` until it is null. Another
    client's specs are not listed (each stays scoreable by its id)."""
    entries = sorted(get_state(request).specs.owned_by(client_of(request)), key=lambda entry: entry.id)
    if after is not None:
        entries = [entry for entry in entries if entry.id > after]
    page = entries[:limit]
    following = page[-1].id if len(entries) > limit else None
    return _json(SpecListResponse(specs=[SpecRecord(id=e.id, spec=e.spec) for e in page], next=following))


@router.get("/{spec_id}", response_model=SpecRecord, responses=ERROR_RESPONSES)
async def get_spec(request: Request, spec_id: str = SpecId) -> Response:
    entry = _registered(get_state(request), spec_id)
    return _json(SpecRecord(id=entry.id, spec=entry.spec))


async def _scored(
    state: EmbedderState, entry: RegisteredSpec, body: SpecRewardsRequest, client: str
) -> tuple[ModelRuntime, np.ndarray, list[str]]:
    """A spec route's body scored by the core, for `client`."""
    runtime = get_runtime(state, entry.spec.model)
    rewards, sentences = await score_states(
        runtime, state.settings, entry, checked_states(state.settings, body), client
    )
    return runtime, rewards, sentences


def _spec_action(action: str, request_model: type, response_model: type) -> Any:
    """`POST /v1/specs/{id}/<action>`, its body parsed by `json_body(request_model)` and documented as FastAPI would."""
    return router.post(
        f"/{{spec_id}}/{action}",
        response_model=response_model,
        responses=ERROR_RESPONSES,
        openapi_extra=documented_body(request_model),
    )


@_spec_action("rewards", SpecRewardsRequest, SpecRewardsResponse)
async def spec_rewards(
    request: Request,
    spec_id: str = SpecId,
    body: SpecRewardsRequest = Depends(json_body(SpecRewardsRequest)),  # noqa: B008 (FastAPI's dependency idiom)
) -> Response:
    state = get_state(request)
    entry = _registered(state, spec_id)
    runtime, rewards, sentences = await _scored(state, entry, body, client_of(request))
    return _json(
        SpecRewardsResponse.model_construct(
            id=entry.id, model=runtime.name, precision=runtime.precision, rewards=rewards.tolist(), sentences=sentences
        )
    )


def _defined(value: float | None) -> float | None:
    return None if value is None or math.isnan(value) else value


@_spec_action("check", SpecCheckRequest, SpecCheckResponse)
async def check_spec(
    request: Request,
    spec_id: str = SpecId,
    body: SpecCheckRequest = Depends(json_body(SpecCheckRequest)),  # noqa: B008 (FastAPI's dependency idiom)
) -> Response:
    state = get_state(request)
    entry = _registered(state, spec_id)
    rows = len(body.observations)
    physical = checked_physical_rewards(body.physical_rewards, rows)
    for name, index in (("rest_index", body.rest_index), ("goal_index", body.goal_index)):
        if index is not None and index >= rows:
            raise ApiError(422, "invalid_request", f"{name}: {index} is not a sample (there are {rows})")
    terminal = checked_terminal(body.terminal, rows)
    runtime, rewards, sentences = await _scored(state, entry, body, client_of(request))
    judged = judge_samples(
        rewards,
        physical,
        rest_index=body.rest_index,
        goal_index=body.goal_index,
        termination=body.termination,
        terminal=terminal,
    )
    return _json(
        SpecCheckResponse(
            id=entry.id,
            model=runtime.name,
            precision=runtime.precision,
            rewards=rewards.tolist(),
            sentences=sentences,
            kendall_tau=_defined(judged.kendall_tau),
            spearman_rho=_defined(judged.spearman_rho),
            spread=judged.spread,
            rest_share=judged.rest_share,
            rest_physical_share=judged.rest_physical_share,
            goal_excess=judged.goal_excess,
            termination=body.termination,
            suggested_shift=suggested_shift(rewards, body.termination, terminal),
            verdict=judged.verdict,
            reasons=judged.reasons,
        )
    )
