"""A client's budget of new texts a second (`linguafluid.embedder.budget`), with a clock the test moves."""

from __future__ import annotations

import pytest
from linguafluid.embedder.budget import BudgetExceededError, TextBudget, begin_request, retry_after_header
from linguafluid.embedder.callers import ANONYMOUS


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_a_request_is_admitted_while_the_balance_is_not_negative_and_the_debt_clears_at_the_rate() -> None:
    clock = Clock()
    budget = TextBudget(per_second=100, burst=1024, clock=clock)
    budget.charge("a", 1024)  # a whole burst at once
    budget.charge("a", 3000)  # admitted: the balance was not negative (0); now -3000
    with pytest.raises(BudgetExceededError) as refused:
        budget.charge("a", 1)
    assert refused.value.retry_after == pytest.approx(30.0) and retry_after_header(refused.value.retry_after) == "30"
    budget.charge("b", 1024)  # another client has its own balance
    budget.charge(ANONYMOUS, 10**9)  # work no request asked for is not charged
    clock.now += 29.0
    with pytest.raises(BudgetExceededError, match=r"retry in 1\.0 s"):
        budget.charge("a", 1)
    clock.now += 1.0
    budget.charge("a", 1)
    clock.now += 10**6  # refills up to the burst, no further
    budget.charge("a", 1025)
    with pytest.raises(BudgetExceededError):
        budget.charge("a", 1)


def test_a_requests_later_passes_are_charged_not_refused() -> None:
    """`/v1/proposals` embeds once per candidate: once admitted, a request's passes all go through (each request is
    a task of its own, whose context holds the admission)."""
    import asyncio

    budget = TextBudget(per_second=10, burst=10, clock=Clock())

    async def request(passes: int) -> None:
        begin_request()  # as the app's ClientIdentity does for each request
        for _ in range(passes):
            budget.charge("a", 10)

    asyncio.run(request(5))
    with pytest.raises(BudgetExceededError):  # the next request: refused
        asyncio.run(request(1))
    with pytest.raises(BudgetExceededError):  # outside any request, every charge is checked
        budget.charge("a", 1)
