"""`POST /v1/proposals`: candidate reward specs from a goal, named quantities and sample states with the client's
own rewards, each judged on the samples and ranked (`linguafluid.spec.proposals`), so a client in any language gets
what `linguafluid prompts propose` gives. Nothing is registered: `POST /v1/specs` with a proposal's `spec` does
that, under the proposal's `id`."""

from __future__ import annotations

from fastapi import APIRouter, Depends, Request, Response
from linguafluid.embedder.bodies import checked_physical_rewards, checked_states, checked_terminal
from linguafluid.embedder.callers import client_of
from linguafluid.embedder.deps import ERROR_RESPONSES, documented_body, get_runtime, get_state, json_body
from linguafluid.embedder.errors import ApiError
from linguafluid.embedder.scoring import check_texts, score_sentences
from linguafluid.proto.rest import ProposalRecord, ProposalRequest, ProposalResponse
from linguafluid.spec import RewardSpec, TemplateError
from linguafluid.spec.proposals import build_candidates, rank
from linguafluid.spec.quantities import ProposalError, Quantity, observation_quantities

router = APIRouter(prefix="/v1/proposals", tags=["reward specs"])


@router.post(
    "", response_model=ProposalResponse, responses=ERROR_RESPONSES, openapi_extra=documented_body(ProposalRequest)
)
async def propose(
    request: Request,
    body: ProposalRequest = Depends(json_body(ProposalRequest)),  # noqa: B008 (FastAPI's dependency idiom)
) -> Response:
    state = get_state(request)
    runtime = get_runtime(state, body.model)
    observations, infos, actions = checked_states(state.settings, body)
    rows = len(observations)
    physical = checked_physical_rewards(body.physical_rewards, rows)
    terminal = checked_terminal(body.terminal, rows)
    check_texts(state.settings, [body.goal], "goal")
    quantities = [
        Quantity(q.name, q.expression, None if q.target is None else float(q.target)) for q in body.quantities
    ]
    try:
        proposals = build_candidates(
            body.goal,
            quantities or observation_quantities(observations.shape[1]),
            observations,
            infos,
            physical,
            actions=actions,
            model=runtime.name,
            termination=body.termination,
            terminal=terminal,
        )
    except (ProposalError, TemplateError) as error:
        raise ApiError(422, "invalid_request", f"quantities: {error}") from error
    rewards, sentences = [], set()
    for candidate in proposals.candidates:  # each distinct sentence checked and embedded once, a reward per sample
        check_texts(state.settings, candidate.sentences, "sentences")
        spec = candidate.spec
        assert isinstance(spec, RewardSpec)  # build_candidates writes plain specs; `rank` weights their parts after
        scores, _ = await score_sentences(
            runtime, spec.goal, candidate.descriptions, spec.transform.build(), client_of(request)
        )
        rewards.append(scores)
        sentences.update(candidate.sentences)
    ranked = rank(proposals, rewards)
    answer = ProposalResponse(
        model=runtime.name,
        precision=runtime.precision,
        termination=body.termination,
        unexplained_by_quantities=proposals.unexplained_by_quantities,
        distinct_sentences=len(sentences),
        proposals=[ProposalRecord.model_validate(candidate.summary()) for candidate in ranked],
    )
    return Response(answer.model_dump_json(), media_type="application/json")
