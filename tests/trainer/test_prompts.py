"""The prompt lab: rank agreement, flat ranges, transforms, and the command end to end (real MiniLM service)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from linguafluid.client import RewardClient
from linguafluid.sim.tasks.pendulum import STATE_BOX as PENDULUM
from linguafluid.spec import TemplateSpec
from linguafluid.trainer.config import load_config
from linguafluid.trainer.prompts import (
    CandidateSpec,
    analyse,
    box_samples,
    collect_states,
    evaluate_candidates,
    judge,
    load_candidates,
)
from scipy.stats import kendalltau

ROOT = Path(__file__).resolve().parents[2]
BURGERS = load_config(ROOT / "configs" / "burgers.yaml")
PAPER_PENDULUM = load_config(ROOT / "configs" / "paper" / "pendulum.yaml")
PENDULUM_CONTRAST = load_config(ROOT / "configs" / "candidates" / "pendulum-contrast.yaml")
PENDULUM_PROJECTION = load_config(ROOT / "configs" / "pendulum.yaml")  # the default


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
    coarse = CandidateSpec(
        name="coarse",
        goal="The flow is calm",
        template=TemplateSpec(
            format="The flow is {size}",
            quantities={"l2": 'info["observation_l2"]'},
            labels={"size": {"of": "l2", "edges": [0.5, 1.0], "names": ["calm", "wavy", "wild"]}},
        ),
    )
    (candidate,) = evaluate_candidates(BURGERS, [coarse], samples, embedder_url=embedder_url)
    assert candidate.analysis.distinct_sentences == 3
    zero = [i for i, sample in enumerate(samples) if sample.policy == "zero"]
    zero_tau = kendalltau(candidate.semantic[zero], candidate.physical[zero]).statistic
    assert set(candidate.policy_tau) == {"random", "zero"}
    assert candidate.policy_tau["zero"] == pytest.approx(zero_tau, nan_ok=True)
    # the physical reward is -L2, so "wavy" holds every state with physical reward in (-1.0, -0.5]
    wavy = [(lo, hi) for lo, hi in candidate.analysis.flat_ranges if lo >= -1.0 - 1e-9 and hi <= -0.5 + 1e-9]
    assert wavy, candidate.analysis.flat_ranges


def test_transforms_preserve_ranking_where_they_should(embedder_url: str) -> None:
    client = RewardClient(embedder_url)
    goal = "Level A L2 = 0.00"
    texts = [f"Level B L2 = {v:.2f}" for v in np.linspace(0.2, 0.29, 10)] + ["collapse L2 = 3.00", "Level A L2 = 0.05"]
    raw = client.rewards(goal, texts)
    minmax = {"kind": "minmax", "best": "Level A L2 = 0.00", "worst": "collapse L2 = 9.99"}
    rescaled = client.rewards(goal, texts, transform=minmax)
    assert np.array_equal(np.argsort(raw, kind="stable"), np.argsort(rescaled, kind="stable"))  # affine, monotone
    baseline = "A description of the state"
    unprojected = client.rewards(goal, texts, transform={"kind": "projection", "baseline": baseline, "alpha": 0.0})
    np.testing.assert_allclose(unprojected, raw, atol=1e-5)  # alpha = 0 is the cosine itself
    projection = {"kind": "projection", "baseline": baseline, "alpha": 1.0}
    projected = client.rewards(goal, [goal, baseline, *texts], transform=projection)
    g, b = client.embed([goal, baseline]).astype(np.float64)
    assert projected[0] == pytest.approx(1.0)  # the goal itself: no residual
    assert projected[1] == pytest.approx(1.0 - 0.5 * float((g - b) @ (g - b)), abs=1e-5)  # the whole direction
    assert np.all(projected[2:] > projected[1])  # every state sentence lies nearer the goal, along g - b
    assert client.calls == 4  # one /reward request per transform, its anchors included


def test_contrast_is_the_difference_of_two_cosines(embedder_url: str) -> None:
    client = RewardClient(embedder_url)
    texts = ["The pendulum is upright", "The pendulum hangs down", "A cat"]
    towards = client.rewards("The pendulum is upright", texts)
    away = client.rewards("The pendulum hangs down", texts)
    contrast = client.rewards(
        "The pendulum is upright", texts, transform={"kind": "contrast", "baseline": "The pendulum hangs down"}
    )
    np.testing.assert_array_equal(contrast, towards - away)  # float32 cosines, subtracted in float64
    assert contrast[0] > 0 > contrast[1]  # like the goal scores up, like the anti-goal scores down


def test_box_grid_covers_the_pendulum_box_and_knows_its_physics() -> None:
    grid = box_samples(PENDULUM, 5)
    assert len(grid) == 25 + 2 and {s.policy for s in grid} == {"grid"}
    assert grid[-2].point == PENDULUM.rest and grid[-1].point == PENDULUM.goal  # the attractor check reads them there
    upright = next(s for s in grid if s.point == {"theta": 0.0, "theta_dot": 0.0})
    assert upright.physical == 0.0 and np.allclose(upright.obs, [1.0, 0.0, 0.0])
    hanging_fast = next(s for s in grid if abs(s.point["theta"] - np.pi) < 1e-9 and s.point["theta_dot"] == 8.0)
    assert np.isclose(hanging_fast.physical, -(np.pi**2 + 0.1 * 64.0), atol=1e-6)


def _judged(config, embedder_url: str):
    samples = box_samples(PENDULUM, 21) + collect_states(config, 200)
    (candidate,) = evaluate_candidates(config, [CandidateSpec.of_config(config)], samples, embedder_url=embedder_url)
    return candidate


def test_the_lab_calls_the_papers_pendulum_template_trapped(mpnet_embedder_url: str) -> None:
    """The paper's numeric template with the paper's model: hanging still scores above almost every state of the
    box, nearly as well as upright (the policy PPO then learns: docs/results)."""
    candidate = _judged(PAPER_PENDULUM, mpnet_embedder_url)
    assert "trapped" in candidate.verdict, candidate.summary()
    assert candidate.attractor is not None and candidate.attractor.rest_excess > 0.5
    assert candidate.reasons and all(isinstance(r, str) and r for r in candidate.reasons)


def test_the_lab_calls_the_contrast_misaimed_and_passes_the_projection(mpnet_embedder_url: str) -> None:
    """The words contrasted with the rest state score "nearly upright and swinging" above the goal's own sentence
    (the policy then settles beside upright); the same words with the goal-baseline projection put the goal on top."""
    contrast = _judged(PENDULUM_CONTRAST, mpnet_embedder_url)
    assert contrast.verdict == "misaimed", contrast.reasons
    assert contrast.attractor is not None and contrast.attractor.goal_excess > 0.05
    projection = _judged(PENDULUM_PROJECTION, mpnet_embedder_url)
    assert projection.verdict == "ok", projection.reasons
    assert projection.attractor is not None and projection.attractor.goal_excess == 0.0
    profile = {p.coordinate: p for p in projection.profiles}["theta"]
    rewards = np.asarray(profile.rewards)
    assert rewards[np.argmin(np.abs(profile.values))] > rewards[0]  # upright beats hanging on the theta profile


def test_judge_names_every_failure() -> None:
    from linguafluid.trainer.prompts import Analysis, AttractorCheck, Candidate

    flat = Analysis(kendall_tau=0.1, spearman_rho=0.1, monotonicity_violations=0.0, flat_ranges=[], spread=1e-6)
    trap = AttractorCheck(
        rest_reward=0.9,
        goal_reward=0.9,
        neighbourhood_reward=0.9,
        rest_percentile=0.9,
        rest_physical_percentile=0.2,
        rest_margin=0.0,
        physical_margin=0.5,
        far_high_share=0.8,
        above_rest_far_share=0.5,
        goal_excess=0.1,
    )
    spec = CandidateSpec(name="x", goal="g", template=PAPER_PENDULUM.template)
    verdict, reasons = judge(Candidate(spec, "m", flat, 0.1, 0.1, trap, [], 0.0))
    assert verdict == "trapped+misaimed+flat+weak" and len(reasons) == 4
    trap.goal_excess = 0.02  # at the margin: the goal counts as on top
    assert judge(Candidate(spec, "m", flat, 0.1, 0.1, trap, [], 0.0))[0] == "trapped+flat+weak"


def test_search_candidates_parse() -> None:
    specs = load_candidates(ROOT / "configs" / "prompt-search" / "pendulum.yaml")
    assert specs[0].name == "paper" and specs[0].template == PAPER_PENDULUM.template
    kinds = {s.reward_transform.kind for s in specs}
    assert {"raw", "contrast", "projection"} <= kinds and {s.model for s in specs} >= {None, "all-MiniLM-L6-v2"}


def test_prompts_command_writes_a_report_with_verdicts(tmp_path: Path, embedder_url: str) -> None:
    goals = tmp_path / "goals.txt"
    goals.write_text("The state is at angle = 0.00, theta_dot = 0.00\nThe pendulum stands upright and still\n")
    command = [
        sys.executable,
        "-m",
        "linguafluid.trainer",
        "prompts",
        "--config",
        str(ROOT / "configs" / "paper" / "pendulum.yaml"),
        "--states",
        "200",
        "--grid",
        "11",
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
    # the config's own reward first, then the other goal with the config's template
    assert len(candidates) == 2 and candidates[0]["goal"] == PAPER_PENDULUM.goal
    # the paper's template: hanging still scores near the goal (trapped, with MiniLM as with mpnet); a goal in words
    # against the numeric sentences: other states' numbers score above the goal state's own (misaimed)
    assert candidates[0]["verdict"].startswith("trapped"), candidates[0]["reasons"]
    assert "misaimed" in candidates[1]["verdict"], candidates[1]["reasons"]
    for candidate in candidates:
        words = candidate["verdict"].split("+")
        assert set(words) <= {"trapped", "misaimed", "flat", "weak"} and len(words) == len(candidate["reasons"])
        assert {"rest_reward", "neighbourhood_reward", "far_high_share", "goal_excess"} <= set(candidate["attractor"])
        assert candidate["sentences_per_1e5_steps"] > 0
        assert set(candidate["kendall_tau_by_policy"]) == {"random", "zero"}
    report_md = (tmp_path / "out" / "report.md").read_text()
    assert "## Verdicts" in report_md and "## Tau by rollout policy" in report_md
    for name in ("relationships.png", "profiles.png"):
        assert_not_blank(tmp_path / "out" / name)


def assert_not_blank(path: Path) -> None:
    import matplotlib.image

    pixels = matplotlib.image.imread(path)
    assert pixels.shape[0] > 100 and pixels.shape[1] > 100
    assert pixels[..., :3].std() > 0.05, f"{path} is blank"


def test_the_lab_judges_a_template_that_reads_the_action(tmp_path: Path, embedder_url: str) -> None:
    """The grid's states are taken as reached by the zero action, the rollouts' by their own: the pendulum's default
    reward with the torque in words, judged over both."""
    import yaml

    config = yaml.safe_load((ROOT / "configs" / "pendulum.yaml").read_text())
    template = config["template"]
    template["format"] += " and the motor {torque}"
    template["quantities"]["push"] = "abs(action[0])"
    template["labels"]["torque"] = {"of": "push", "edges": [0.1, 1.0], "names": ["rests", "pushes", "strains"]}
    path = tmp_path / "pendulum-torque.yaml"
    path.write_text(yaml.safe_dump(config))
    command = [sys.executable, "-m", "linguafluid.trainer", "prompts", "--config", str(path), "--states", "200"]
    options = ["--grid", "5", "--embedder", embedder_url, "--out", str(tmp_path / "out")]
    result = subprocess.run([*command, *options], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    (candidate,) = json.loads((tmp_path / "out" / "report.json").read_text())["candidates"]
    assert candidate["verdict"] and candidate["profiles"], candidate["reasons"]  # the grid's profiles, scored
    assert candidate["analysis"]["distinct_sentences"] > 10


def test_the_check_takes_states_from_trained_policies(tmp_path: Path, embedder_url: str) -> None:
    """`prompts --config --states-from RUN` (repeatable, the same as --policy): each run folder's policy adds its
    states to the check, and the report counts them by policy."""
    swing_up = ROOT / "docs" / "results" / "pendulum__physical__0__20261213-091336"
    command = [
        sys.executable, "-m", "linguafluid.trainer", "prompts", "--config", str(ROOT / "configs" / "pendulum.yaml"),
        "--states", "300", "--grid", "1", "--states-from", str(swing_up), "--states-from", str(swing_up),
        "--embedder", embedder_url, "--out", str(tmp_path / "out"),
    ]  # fmt: skip
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    (candidate,) = json.loads((tmp_path / "out" / "report.json").read_text())["candidates"]
    assert set(candidate["kendall_tau_by_policy"]) == {"random", "zero", "trained"}
