"""`POST /reward`: the hot path. One call per vector step, one description per env."""

from __future__ import annotations

from fastapi import APIRouter, Depends, Request, Response
from linguafluid.embedder.deps import ERROR_RESPONSES, check_texts, embed_texts, get_runtime, get_state, require_api_key
from linguafluid.embedder.similarity import cosine_rewards
from linguafluid.proto.rest import RewardRequest, RewardResponse

router = APIRouter(dependencies=[Depends(require_api_key)])


@router.post("/reward", response_model=RewardResponse, responses=ERROR_RESPONSES)  # type: ignore[arg-type]
async def reward(body: RewardRequest, request: Request) -> Response:
    state = get_state(request)
    runtime = get_runtime(state, body.model)
    check_texts(state, [body.goal], "goal")
    check_texts(state, body.descriptions, "descriptions")
    vectors, cached = await embed_texts(runtime, [body.goal, *body.descriptions])
    rewards = cosine_rewards(vectors[0], vectors[1:])
    answer = RewardResponse.model_construct(model=runtime.name, rewards=rewards.tolist(), cached=cached[1:])
    return Response(answer.model_dump_json(), media_type="application/json")
