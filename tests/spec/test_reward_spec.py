"""RewardSpec: a config's reward part, validated like a config, named by a hash of its canonical form."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from linguafluid.spec import RewardSpec, TransformSpec, cosine_rewards
from linguafluid.trainer.config import load_config
from pydantic import ValidationError

ROOT = Path(__file__).resolve().parents[2]
PENDULUM = ROOT / "configs" / "pendulum.yaml"


def test_a_configs_reward_part_is_its_spec() -> None:
    assert RewardSpec.from_file(PENDULUM) == load_config(PENDULUM).reward_spec()


def test_the_id_ignores_what_does_not_change_the_reward() -> None:
    spec = RewardSpec.from_file(ROOT / "configs" / "candidates" / "pendulum-contrast.yaml")
    same = spec.model_copy(
        update={"transform": TransformSpec(kind="contrast", baseline=spec.transform.baseline, alpha=0.9)}
    )
    assert same.id == spec.id  # a contrast reads no alpha
    other = spec.model_copy(update={"goal": "The pendulum is upright"})
    assert other.id != spec.id and spec.id.startswith("rs-") and len(spec.id) == 27
    assert spec.model_copy(update={"model": "all-MiniLM-L6-v2"}).id != spec.id  # the model is part of the reward


@pytest.mark.parametrize(
    ("change", "named"),
    [
        ({"transform": {"kind": "minmax", "best": "a"}}, "best"),
        ({"transform": {"kind": "projection", "baseline": "b", "alpha": 2}}, "alpha"),
        ({"template": {"format": "{x}", "quantities": {"x": "obs[0] ** obs.__class__"}}}, "Attribute"),
        (
            {
                "template": {
                    "format": "{x}",
                    "quantities": {"x": "obs[0]"},
                    "labels": {"y": {"of": "x", "edges": [1, 0], "names": ["a", "b", "c"]}},
                }
            },
            "increase",
        ),
        (
            {
                "template": {
                    "format": "{x}",
                    "quantities": {"x": "obs[0]"},
                    "labels": {"y": {"of": "x", "edges": ["inf"], "names": ["a", "b"]}},
                }
            },
            "finite",
        ),
        ({"goal": ""}, "goal"),
        ({"colour": "blue"}, "colour"),
    ],
)
def test_a_bad_spec_names_the_field(change: dict, named: str) -> None:
    raw = RewardSpec.from_file(PENDULUM).model_dump(exclude_none=True)
    with pytest.raises(ValidationError, match=named):
        RewardSpec.model_validate({**raw, **change})


def test_transforms_apply_to_unit_vectors() -> None:
    rng = np.random.default_rng(0)
    vectors = rng.normal(size=(6, 8)).astype(np.float32)
    vectors /= np.linalg.norm(vectors, axis=1, keepdims=True)
    goal, anchor, states = vectors[0], vectors[1:2], vectors[2:]
    raw = TransformSpec().build().apply(goal, anchor[:0], states)
    np.testing.assert_array_equal(raw, cosine_rewards(goal, states))
    contrast = TransformSpec(kind="contrast", baseline="b").build().apply(goal, anchor, states)
    np.testing.assert_array_equal(contrast, raw - cosine_rewards(anchor[0], states).astype(np.float64))
    projection = TransformSpec(kind="projection", baseline="b", alpha=0.0).build()
    np.testing.assert_allclose(projection.apply(goal, anchor, states), raw, atol=1e-6)  # alpha 0: the cosine
    at_goal = TransformSpec(kind="projection", baseline="b", alpha=0.75).build().apply(goal, anchor, goal[None])
    assert at_goal[0] == pytest.approx(1.0)


def test_a_shift_adds_to_every_transform_and_changes_no_id_without_one() -> None:
    import numpy as np
    from linguafluid.spec import TransformSpec

    rng = np.random.default_rng(1)
    vectors = rng.normal(size=(6, 8))
    vectors /= np.linalg.norm(vectors, axis=1, keepdims=True)
    goal, anchors, states = vectors[0], vectors[1:3], vectors[3:]
    for kind, extra in (
        ("raw", {}),
        ("contrast", {"baseline": "b"}),
        ("projection", {"baseline": "b"}),
        ("minmax", {"best": "b", "worst": "w"}),
    ):
        plain = TransformSpec(kind=kind, **extra)
        shifted = TransformSpec(kind=kind, shift=-0.25, **extra)
        assert "shift" not in plain.canonical() and shifted.canonical()["shift"] == -0.25
        used = anchors[: len(plain.build().anchors)]
        if kind == "minmax":
            used = np.stack([goal * 0.9 + 0.1 * states[0], states[1]])  # best above worst
            used /= np.linalg.norm(used, axis=1, keepdims=True)
        np.testing.assert_array_equal(
            shifted.build().apply(goal, used, states), plain.build().apply(goal, used, states) - 0.25
        )
