"""One path for proposals: `prompts propose` asks the service (`POST /v1/proposals`) for the candidates and their
judgements, and keeps only the rollouts and the files. Held here against the path it replaced, on a fixed sample:
the candidates built in this process (`build_candidates`), each registered and scored through `SpecScorer`, ranked
by `rank`. The same candidates, ids, verdicts and figures, bit for bit, from the real MiniLM model over real HTTP."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from linguafluid.client import RewardClient
from linguafluid.spec import RewardSpec
from linguafluid.spec.judging import termination_of
from linguafluid.spec.proposals import build_candidates, rank
from linguafluid.spec.quantities import Quantity
from linguafluid.spec.scorer import SpecScorer
from linguafluid.spec.weighted import goals_of
from linguafluid.trainer.config import ConfigError
from linguafluid.trainer.prompts.propose import propose
from linguafluid.trainer.prompts.sampling import rollout_states

ANGLE = [Quantity("angle", "obs[2]", 0.0), Quantity("cart", "obs[0]", 0.0)]
GOAL = "The pole is upright above the centred cart"


def test_the_service_judges_the_candidates_as_the_client_side_path_did(embedder_url: str) -> None:
    samples = rollout_states(lambda: gym.make("CartPole-v1"), 400, policies=("random", "held"), seed=3)
    observations = np.array([s.obs for s in samples], dtype=np.float64)
    actions = np.array([[s.action] for s in samples], dtype=np.float64)
    physical = -np.abs(observations[:, 2])  # a proxy that ranks: the pole's distance to upright
    terminal = np.array([s.terminated for s in samples])
    kind = termination_of(np.array([s.physical for s in samples]), terminal)
    assert kind == "failure"  # the sign rule is part of what is compared
    with RewardClient(embedder_url, timeout_s=600) as client:
        new = client.propose(
            GOAL, ANGLE, observations, physical, actions=actions, termination=kind, terminal=terminal.tolist()
        )
        old_set = build_candidates(
            GOAL,
            ANGLE,
            observations,
            None,
            physical,
            actions=actions,
            model=new.model,
            termination=kind,
            terminal=terminal,
        )
        rewards = [
            SpecScorer(c.spec, client).score(observations, [{}] * len(observations), c.descriptions, actions)[0]
            for c in old_set.candidates
        ]
    old = [c.summary() for c in rank(old_set, rewards)]
    # 39 candidates of both quantities, 24 of one quantity alone (2 quantities x 6 ladders x 2 goals), those
    # weighted in pairs where the fit keeps both, and the 12 pairs weighted equally
    weighted = sum(p.kind == "weighted" for p in new.proposals)
    assert sum(p.kind == "equal" for p in new.proposals) == 12 and weighted >= 6
    assert len(new.proposals) == len(old) == 39 + 24 + weighted + 12
    assert [p.model_dump() | {"spec": p.spec.model_dump(exclude_none=True)} for p in new.proposals] == old
    assert new.unexplained_by_quantities == old_set.unexplained_by_quantities
    embedded = [c for c in old_set.candidates if isinstance(c.spec, RewardSpec)]  # a weighted one adds its parts
    assert new.distinct_sentences == len({s for c in embedded for s in c.sentences})


def test_propose_writes_what_the_service_ranked(embedder_url: str) -> None:
    with RewardClient(embedder_url, timeout_s=600) as client:
        run = propose("CartPole-v1", GOAL, ANGLE, client=client, rollout_steps=600, states=200)
        calls = client.calls
    assert [c.rank for c in run.ranked] == list(range(1, len(run.ranked) + 1))
    assert run.ranked[0].spec.model  # the model the candidates were judged with is named in the winner
    assert calls == 0  # no reward was scored on this side: the service judged them
    from linguafluid.trainer.prompts.proposal_files import report_markdown

    # here the template's own sentence of the best words wins: the report says so, and names the best candidate
    # that kept the user's goal
    yours = next(c for c in run.ranked if goals_of(c.spec) == [GOAL])
    assert goals_of(run.ranked[0].spec) != [GOAL] and yours.rank > 1
    assert f"the best candidate with your goal, {yours.name}, ranks {yours.rank}" in report_markdown(run)


def test_too_many_states_for_one_proposal_request_is_one_line(embedder_url: str) -> None:
    with RewardClient(embedder_url, timeout_s=600) as client, pytest.raises(ConfigError, match="limit 1024"):
        propose("CartPole-v1", GOAL, ANGLE, client=client, rollout_steps=3000, states=1500)


def test_states_that_overflowed_are_left_out_and_counted(embedder_url: str, tmp_path: Path) -> None:
    """A PDE that random play drives to overflow leaves states with an infinite energy: they are not judged (the
    service would refuse them), and the report says how many."""
    from linguafluid.trainer.prompts.proposal_files import report_markdown

    module = tmp_path / "overflowing.py"
    module.write_text(
        "import gymnasium as gym, numpy as np\n"
        "class Overflowing(gym.Env):\n"
        "    observation_space = gym.spaces.Box(-np.inf, np.inf, (1,))\n"
        "    action_space = gym.spaces.Box(-1.0, 1.0, (1,))\n"
        "    def reset(self, seed=None, options=None):\n"
        "        super().reset(seed=seed); self.t = 0\n"
        "        return np.zeros(1, np.float32), {'energy': 0.0}\n"
        "    def step(self, action):\n"
        "        self.t += 1; energy = float('inf') if self.t % 5 == 0 else float(self.t)\n"
        "        return np.array([self.t], np.float32), -min(energy, 1e9), False, self.t >= 20, {'energy': energy}\n"
        "gym.register('test/Overflowing-v0', entry_point=Overflowing)\n"
    )
    import sys

    sys.path.insert(0, str(tmp_path))
    try:
        with RewardClient(embedder_url, timeout_s=600) as client:
            run = propose(
                "test/Overflowing-v0", "The energy is zero", [Quantity("energy", 'info["energy"]', 0.0)],
                client=client, imports=["overflowing"], rollout_steps=400, states=100,
            )  # fmt: skip
    finally:
        sys.path.remove(str(tmp_path))
    assert run.non_finite_states == 80  # every fifth step of 400
    assert "80 rollout states held a NaN or an infinity" in report_markdown(run)
