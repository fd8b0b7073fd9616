"""`prompts propose` also proposes over the numbers a step's info carries that no quantity reads: an env that
reports the cost its reward charges gets candidates reading it without the user naming it. A toy env whose
observation hides the cost and whose info carries it, the real MiniLM model over real HTTP."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from linguafluid.client import RewardClient
from linguafluid.proto.rest import ProposalRecord, ProposalResponse
from linguafluid.spec.quantities import Quantity
from linguafluid.trainer.prompts.info_numbers import PREFIX, merged, unnamed_info_quantities
from linguafluid.trainer.prompts.proposal_files import report_markdown
from linguafluid.trainer.prompts.propose import propose

HIDDEN_COST = '''
import gymnasium as gym, numpy as np
class HiddenCost(gym.Env):
    """The observation is noise; the cost (how far a hidden state is from 0) is in the info, with a decoy."""
    observation_space = gym.spaces.Box(-np.inf, np.inf, (2,))
    action_space = gym.spaces.Box(-1.0, 1.0, (1,))
    def reset(self, seed=None, options=None):
        super().reset(seed=seed); self.x = float(self.np_random.uniform(-2, 2)); self.t = 0
        return self.np_random.normal(size=2).astype(np.float32), {}
    def step(self, action):
        self.x += float(action[0]) * 0.5; self.t += 1
        cost = self.x ** 2
        info = {"cost": cost, "decoy": float(self.np_random.normal()), "steps_left": 50 - self.t,
                "field": np.zeros(3), "label": "text"}
        return self.np_random.normal(size=2).astype(np.float32), -cost, False, self.t >= 50, info
gym.register("test/HiddenCost-v0", entry_point=HiddenCost)
'''


def test_the_info_numbers_that_follow_the_proxy_are_proposed_unless_named() -> None:
    rng = np.random.default_rng(0)
    cost = rng.uniform(0, 4, 300)
    infos = [
        {"cost": c, "decoy": float(rng.normal()), "constant": 1.0, "TimeLimit.truncated": False, "bad key": c}
        for c in cost
    ]
    found = unnamed_info_quantities(infos, -cost, [])
    assert found[0].name == "cost" and found[0].expression == 'info["cost"]' and found[0].target is None
    assert {q.name for q in found} <= {"cost", "decoy"}  # no constant, no bookkeeping, no key a template cannot name
    named = [Quantity("cost", 'info["cost"]', 0.0)]
    assert "cost" not in {q.name for q in unnamed_info_quantities(infos, -cost, named)}  # read already


def test_both_answers_rank_together_by_the_services_key() -> None:
    def record(name: str, verdict: str, tau_a: float, reasons: int = 0) -> ProposalRecord:
        spec = {"goal": "g", "template": {"format": "{x:.1f}", "quantities": {"x": "obs[0]"}}}
        return ProposalRecord(
            rank=0, name=name, id="rs-0", spec=spec, verdict=verdict, reasons=["r"] * reasons, kendall_tau=tau_a,
            kendall_tau_a=tau_a, spearman_rho=tau_a, spread=1.0, distinct_sentences=3, unexplained_by_words=0.1,
        )  # fmt: skip

    def answer(*records: ProposalRecord) -> ProposalResponse:
        return ProposalResponse(
            model="m", precision="fp32", termination=None, unexplained_by_quantities=0.0, proposals=list(records)
        )

    named = answer(record("a", "ok", 0.5), record("b", "weak", 0.9, 1))
    unnamed = answer(record("c", "ok", 0.7), record("d", "ok", 0.2))
    ranked = merged(named, unnamed)
    assert [r.name for r in ranked] == [f"{PREFIX}c", "a", f"{PREFIX}d", "b"]
    assert [r.rank for r in ranked] == [1, 2, 3, 4]


def test_propose_reads_the_cost_the_info_carries(embedder_url: str, tmp_path: Path) -> None:
    (tmp_path / "hidden_cost.py").write_text(HIDDEN_COST)
    sys.path.insert(0, str(tmp_path))
    try:
        with RewardClient(embedder_url, timeout_s=600) as client:
            kwargs = {"client": client, "imports": ["hidden_cost"], "rollout_steps": 1000, "states": 300}
            run = propose("test/HiddenCost-v0", "The cost is low", [], **kwargs)
            plain = propose("test/HiddenCost-v0", "The cost is low", [], info_numbers=False, **kwargs)
    finally:
        sys.path.remove(str(tmp_path))
    assert run.info_numbers[0].name == "cost"
    best = run.ranked[0]
    assert best.name.startswith(PREFIX) and best.verdict == "ok"  # the hidden cost, read, ranks first
    assert best.kendall_tau_a is not None and best.kendall_tau_a > 0.5
    assert all(not p.name.startswith(PREFIX) for p in plain.ranked) and not plain.info_numbers
    top = plain.ranked[0].kendall_tau_a
    assert top is None or top < 0.2  # the observation is noise: nothing over it ranks
    assert "Also proposed over the info's numbers that no quantity reads: cost" in report_markdown(run)
    assert [r.rank for r in run.ranked] == list(range(1, len(run.ranked) + 1))
