"""`POST /reward`: the hot path. One call per vector step, one description per env."""

from __future__ import annotations

from fastapi import APIRouter, Request, Response
from linguafluid.embedder.callers import client_of
from linguafluid.embedder.deps import ERROR_RESPONSES, get_runtime, get_state
from linguafluid.embedder.scoring import check_texts, score_sentences
from linguafluid.proto.rest import RewardRequest, RewardResponse
from linguafluid.spec import TransformSpec

router = APIRouter()


@router.post("/reward", response_model=RewardResponse, responses=ERROR_RESPONSES)
async def reward(body: RewardRequest, request: Request) -> Response:
    state = get_state(request)
    runtime = get_runtime(state, body.model)
    transform = (body.transform or TransformSpec()).build()
    check_texts(state.settings, [body.goal], "goal")
    check_texts(state.settings, list(transform.anchors), "transform")
    check_texts(state.settings, body.descriptions, "descriptions")
    rewards, cached = await score_sentences(runtime, body.goal, body.descriptions, transform, client_of(request))
    answer = RewardResponse.model_construct(
        model=runtime.name, precision=runtime.precision, rewards=rewards.tolist(), cached=cached
    )
    return Response(answer.model_dump_json(), media_type="application/json")
