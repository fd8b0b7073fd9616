"""The template engine: the paper's sentences, bin edges, NaN, out of range, and malformed templates."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from linguafluid.spec.templates import StateTemplate, TemplateError
from linguafluid.trainer.config import load_config

ROOT = Path(__file__).resolve().parents[2]


def test_pendulum_sentence_is_the_papers() -> None:
    template = load_config(ROOT / "configs" / "paper" / "pendulum.yaml").template.build()
    theta, theta_dot = 1.2, 4.0
    obs = np.array([math.cos(theta), math.sin(theta), theta_dot], dtype=np.float32)
    assert template.describe(obs, {}) == "The state is at angle = 1.20, theta_dot = 4.00"


@pytest.mark.parametrize(
    ("theta", "theta_dot", "sentence"),
    [
        (0.0, 0.0, "The pendulum is upright and still"),
        (-0.1, 0.5, "The pendulum is nearly upright and moving slowly"),  # 5.7 degrees from upright
        (1.2, -3.0, "The pendulum is leaning far over and swinging fast"),  # 68.8 degrees
        (1.6, 2.5, "The pendulum is below horizontal and swinging fast"),  # 2.5 rad/s: the bin above
        (3.1, 6.0, "The pendulum is hanging straight down and spinning wildly"),
    ],
)
def test_default_pendulum_sentences_name_position_and_motion(theta: float, theta_dot: float, sentence: str) -> None:
    template = load_config(ROOT / "configs" / "pendulum.yaml").template.build()
    obs = np.array([math.cos(theta), math.sin(theta), theta_dot], dtype=np.float32)
    assert template.describe(obs, {}) == sentence


@pytest.mark.parametrize(
    ("l2", "sentence"),
    [
        (0.0, "Level A L2 = 0.00"),
        (0.1999, "Level A L2 = 0.20"),  # the label follows the value, the number is rounded for reading
        (0.2, "Level B L2 = 0.20"),
        (0.25, "Level B L2 = 0.25"),
        (0.6, "excellent L2 = 0.60"),
        (1.0999, "bad L2 = 1.10"),
        (1.1, "collapse L2 = 1.10"),
        (57.0, "collapse L2 = 57.00"),
        (-0.5, "Level A L2 = -0.50"),  # below the first edge: the first, open-ended bin
    ],
)
def test_burgers_bins_of_the_papers_template(l2: float, sentence: str) -> None:
    template = load_config(ROOT / "configs" / "paper" / "burgers.yaml").template.build()
    assert template.describe(np.zeros(10), {"observation_l2": l2}) == sentence


def test_non_finite_quantities_are_errors_not_sentences() -> None:
    template = load_config(ROOT / "configs" / "burgers.yaml").template.build()
    for bad in (math.nan, math.inf):
        with pytest.raises(TemplateError, match="cannot be described"):
            template.describe(np.zeros(10), {"observation_l2": bad})


def test_missing_info_key_is_a_clear_error() -> None:
    template = load_config(ROOT / "configs" / "burgers.yaml").template.build()
    with pytest.raises(TemplateError, match="observation_l2"):
        template.describe(np.zeros(10), {})


@pytest.mark.parametrize(
    ("format", "quantities", "labels", "message"),
    [
        ("{x:.2f}", {"x": "obs[0"}, None, "cannot parse"),
        ("{x:.2f}", {"x": "__import__('os')"}, None, "only"),
        ("{x:.2f}", {"x": "obs.__class__"}, None, "Attribute is not allowed"),
        ("{x:.2f}", {"x": "state[0]"}, None, "unknown name 'state'"),
        ("{y:.2f}", {"x": "obs[0]"}, None, "unknown fields"),
        ("no fields", {"x": "obs[0]"}, None, "at least one"),
        ("{lab}", {"x": "obs[0]"}, {"lab": {"of": "x", "edges": [1, 1], "names": ["a", "b", "c"]}}, "increase"),
        ("{lab}", {"x": "obs[0]"}, {"lab": {"of": "x", "edges": [1], "names": ["a"]}}, "need 2 names"),
        ("{lab}", {"x": "obs[0]"}, {"lab": {"of": "z", "edges": [1], "names": ["a", "b"]}}, "unknown quantity"),
        ("{lab}", {"x": "obs[0]"}, {"lab": {"edges": [1], "names": ["a", "b"]}}, "needs 'of'"),
    ],
)
def test_malformed_templates_are_rejected(format: str, quantities: dict, labels: dict | None, message: str) -> None:
    with pytest.raises(TemplateError, match=message):
        StateTemplate(format, quantities, labels)


def test_functions_and_arithmetic() -> None:
    template = StateTemplate(
        "{a:.1f} {b:.1f} {c:.3f}", {"a": "norm(obs)", "b": "-obs[0] ** 2 + 1", "c": 'info["k"] / 4'}
    )
    assert template.describe(np.array([3.0, 4.0]), {"k": 1.0}) == "5.0 -8.0 0.250"


@pytest.mark.parametrize(
    ("cp", "sentence"),
    [
        (0.0, "Drag is negligible, well done, C_P^2 = 0.000"),
        (0.1, "Drag is minimal with slight resistance, C_P^2 = 0.010"),  # C_P^2 = 0.01 opens the second bin
        (-0.3, "Drag is mild but noticeable, C_P^2 = 0.090"),
        (0.4, "Drag is moderate and affecting motion, C_P^2 = 0.160"),
        (0.5, "Drag is strong and significantly slowing flow, C_P^2 = 0.250"),
        (2.0, "Severe drag condition detected, flow heavily impeded, C_P^2 = 4.000"),
    ],
)
def test_cylinder_bins_of_the_papers_template(cp: float, sentence: str) -> None:
    template = load_config(ROOT / "configs" / "paper" / "cylinder.yaml").template.build()
    assert template.describe(np.zeros(4), {"C_P": cp}) == sentence


@pytest.mark.parametrize(
    ("l2", "sentence"),
    [
        (0.0, "The fluid is perfectly still"),
        (0.0099, "The fluid is perfectly still"),
        (0.01, "The fluid is completely still"),
        (0.1, "The fluid is quite still"),
        (0.44, "The fluid is moving"),
        (0.45, "The fluid is stormy"),
        (40.0, "The fluid is stormy"),
    ],
)
def test_burgers_default_ladder(l2: float, sentence: str) -> None:
    template = load_config(ROOT / "configs" / "burgers.yaml").template.build()
    assert template.describe(np.zeros(10), {"observation_l2": l2}) == sentence


@pytest.mark.parametrize(
    ("cp", "sentence"),
    [
        (0.0, "The body feels no drag"),
        (-0.3, "The body feels little drag"),  # thrust counts by its size, as the physical reward -|C_P| does
        (0.34, "The body feels little drag"),
        (1.11, "The body feels heavy drag"),
        (3.0, "The body feels heavy drag"),
    ],
)
def test_cylinder_default_ladder(cp: float, sentence: str) -> None:
    template = load_config(ROOT / "configs" / "cylinder.yaml").template.build()
    assert template.describe(np.zeros(4), {"C_P": cp}) == sentence


@pytest.mark.parametrize(
    ("format", "quantities", "message"),
    [
        ("{x}", {"x": "9**9**9"}, "fails for every state"),
        ("{x}", {"x": "obs[0] + sqrt(-1)"}, "fails for every state"),
        ("{x}", {"x": "'a' * 999999999"}, "constant"),
        ("{x}", {"x": "obs[0] + " * 50 + "1"}, "characters"),
        ("{x}", {"x": "abs(" * 60 + "obs[0]" + ")" * 60}, "nodes"),
        ("{x:999999}", {"x": "obs[0]"}, "widths"),
        ("{x:{x}}", {"x": "obs[0]"}, "nested"),
        ("{x}" * 400, {"x": "obs[0]"}, "characters"),
        ("{x}", {f"q{i}": "obs[0]" for i in range(17)}, "quantities"),
    ],
)
def test_every_part_of_a_template_is_bounded(format: str, quantities: dict[str, str], message: str) -> None:
    with pytest.raises(TemplateError, match=message):
        StateTemplate(format, quantities)


def test_a_float32_observation_reads_as_its_float64_copy() -> None:
    """The trainer's float32 observation and the service's JSON copy of it give the same sentence."""
    template = StateTemplate("{x:.9f}", {"x": "obs[0] * 0.1 + obs[1] / 3"})
    observation = np.array([0.7853982, -1.2345678], dtype=np.float32)
    assert template.describe(observation, {}) == template.describe(np.array(observation.tolist()), {})


def test_reads_info_says_whether_a_sentence_needs_the_info() -> None:
    assert StateTemplate("{x}", {"x": 'info["C_P"] ** 2'}).reads_info
    assert not StateTemplate("{x}", {"x": "abs(obs[2])"}).reads_info
