"""The prompt lab: rank agreement, flat ranges, transforms, and the command end to end (real MiniLM service)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from linguafluid.trainer.config import load_config
from linguafluid.trainer.prompts import analyse, collect_states, evaluate_prompts
from linguafluid.trainer.reward import RewardClient
from linguafluid.trainer.templates import StateTemplate
from linguafluid.trainer.transforms import GoalBaselineProjection, MinMaxBetweenAnchors, RawCosine

BURGERS = load_config("configs/burgers.yaml")


def test_monotone_relationship_has_tau_one_and_no_flat_range() -> None:
    physical = np.linspace(-2.0, 0.0, 400)
    semantic = 0.5 + 0.2 * np.tanh(physical) + 0.01 * physical**3  # strictly increasing
    analysis = analyse(physical, semantic)
    assert analysis.kendall_tau > 0.999 and analysis.spearman_rho > 0.999
    assert analysis.flat_ranges == [] and analysis.monotonicity_violations == 0


def test_reversed_relationship_is_all_violations() -> None:
    physical = np.linspace(0, 1, 200)
    analysis = analyse(physical, -physical)
    assert analysis.kendall_tau < -0.999 and analysis.monotonicity_violations == 1.0


def test_repeated_sentence_over_a_range_is_reported_flat(embedder_url: str) -> None:
    samples = collect_states(BURGERS, 300)
    coarse = {
        "coarse": StateTemplate(
            "The flow is {size}",
            {"l2": 'info["observation_l2"]'},
            {"size": {"of": "l2", "edges": [0.5, 1.0], "names": ["calm", "wavy", "wild"]}},
        )
    }
    (raw, *_) = [
        c
        for c in evaluate_prompts(
            BURGERS,
            embedder_url=embedder_url,
            models=[None],
            goals=["The flow is calm"],
            templates=coarse,
            samples=samples,
        )
        if c.transform == "raw"
    ]
    assert raw.analysis.distinct_sentences == 3
    # the physical reward is -L2, so "wavy" holds every state with physical reward in (-1.0, -0.5]
    wavy = [(lo, hi) for lo, hi in raw.analysis.flat_ranges if lo >= -1.0 - 1e-9 and hi <= -0.5 + 1e-9]
    assert wavy, raw.analysis.flat_ranges


def test_transforms_preserve_ranking_where_they_should(embedder_url: str) -> None:
    client = RewardClient(embedder_url)
    goal = "Level A L2 = 0.00"
    texts = [f"Level B L2 = {v:.2f}" for v in np.linspace(0.2, 0.29, 10)] + ["collapse L2 = 3.00", "Level A L2 = 0.05"]
    raw = RawCosine()(client, goal, texts)
    rescaled = MinMaxBetweenAnchors("Level A L2 = 0.00", "collapse L2 = 9.99")(client, goal, texts)
    assert np.array_equal(np.argsort(raw, kind="stable"), np.argsort(rescaled, kind="stable"))  # affine, monotone
    unprojected = GoalBaselineProjection("A description of the state", alpha=0.0)(client, goal, texts)
    np.testing.assert_allclose(unprojected, raw, atol=1e-5)  # alpha = 0 is the cosine itself
    projected = GoalBaselineProjection("A description of the state", alpha=1.0)(client, goal, texts)
    assert projected.shape == raw.shape and np.all(projected <= 1.0 + 1e-9)


def test_prompts_command_writes_a_ranked_report(tmp_path: Path, embedder_url: str) -> None:
    goals = tmp_path / "goals.txt"
    goals.write_text("The state is at angle = 0.00, theta_dot = 0.00\nThe pendulum stands upright and still\n")
    command = [
        sys.executable,
        "-m",
        "linguafluid.trainer",
        "prompts",
        "--config",
        "configs/pendulum.yaml",
        "--states",
        "200",
        "--goals",
        str(goals),
        "--embedder",
        embedder_url,
        "--out",
        str(tmp_path / "out"),
    ]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    candidates = report["candidates"]
    assert len(candidates) == 2 * 3 and candidates[0]["model"] == "all-MiniLM-L6-v2"
    taus = [c["analysis"]["kendall_tau"] for c in candidates]
    assert taus == sorted(taus, reverse=True)
    assert "## Recommendation" in (tmp_path / "out" / "report.md").read_text()
    assert (tmp_path / "out" / "relationships.png").stat().st_size > 10_000
