"""A batch of states gets the very sentences its states get one by one (`describe_many` against `describe`), by
columns where the template allows it and state by state where it does not, and its errors name the state."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
from linguafluid.spec import RewardSpec, StateTemplate, TemplateError
from linguafluid.spec.templates import COLUMNS_FROM

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = sorted(
    [*ROOT.glob("configs/*.yaml"), *ROOT.glob("configs/paper/*.yaml"), *ROOT.glob("configs/candidates/*.yaml")]
)


def _info_keys(template: StateTemplate) -> set[str]:
    return {
        node.slice.value
        for source in template.sources.values()
        for node in ast.walk(ast.parse(source, mode="eval"))
        if isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name) and node.value.id == "info"
    }


def _states(rng: np.random.Generator, rows: int, dim: int) -> np.ndarray:
    """Random states at several scales, with the awkward values a float can take: zeros of both signs, values on
    the shipped bin edges, tiny and large numbers."""
    scale = rng.choice([1e-6, 0.05, 0.3, 1.0, 8.0, 1e6], size=(rows, 1))
    states = rng.normal(size=(rows, dim)) * scale
    awkward = np.array([0.0, -0.0, 0.05, 0.15, 0.25, 1.0, -1.0, 5.0, 1e-300, -1e300])
    mask = rng.random((rows, dim)) < 0.15
    states[mask] = rng.choice(awkward, size=int(mask.sum()))
    return states


def _expect_same(template: StateTemplate, states: np.ndarray, infos: list[dict[str, float]] | None) -> None:
    """Equal sentences, or the same error about the same (first) state that cannot be described."""
    one_by_one = []
    for row, state in enumerate(states):
        try:
            one_by_one.append(template.describe(state, infos[row] if infos else {}))
        except TemplateError as error:
            with pytest.raises(TemplateError) as batch_error:
                template.describe_many(states, infos)
            assert (batch_error.value.row, str(batch_error.value)) == (row, str(error))
            return
    assert template.describe_many(states, infos) == one_by_one


@pytest.mark.parametrize("config", CONFIGS, ids=lambda p: str(p.relative_to(ROOT / "configs")))
def test_every_shipped_template_gives_the_same_sentences_by_batch(config: Path) -> None:
    template = RewardSpec.from_file(config).template.build()
    assert template._columns is not None, "every shipped template is simple enough for columns"
    rng = np.random.default_rng(0)
    keys = _info_keys(template)
    for _ in range(10):
        states = _states(rng, 400, 64)
        infos = [{key: float(v) for key, v in zip(keys, _states(rng, 1, len(keys))[0], strict=True)} for _ in states]
        _expect_same(template, states, infos if keys else None)


ARITHMETIC = StateTemplate(
    "a = {a:.3f}, b = {b:+.6e}, c = {c!r} {m}",
    {
        "a": "atan2(obs[1], obs[0]) ** 2 % 3 - obs[2] / 7",
        "b": "min(obs[2], 1) - max(obs[0], -0.5) / sqrt(abs(obs[1]) + 1) + (-obs[3]) % 0.7",
        "c": "obs[-1] * 2 + 3 ** 2 - info['x']",
    },
    {"m": {"of": "b", "edges": [-1, 0, 1], "names": ["w", "x", "y", "z"]}},
)


def test_arithmetic_of_every_kind_gives_the_same_sentences_by_batch() -> None:
    assert ARITHMETIC._columns is not None
    rng = np.random.default_rng(1)
    for _ in range(5):
        states = _states(rng, 500, 4)
        _expect_same(ARITHMETIC, states, [{"x": float(v)} for v in rng.normal(size=500)])


def test_zeros_of_both_signs_are_written_as_one_by_one() -> None:
    template = StateTemplate("{x:.2f} {y:.2f}", {"x": "obs[0] * 1", "y": "min(obs[0], obs[1])"})
    states = np.tile([[0.0, -0.0], [-0.0, 0.0], [-0.0, -0.0], [0.0, 0.0]], (COLUMNS_FROM, 1))
    assert template.describe_many(states)[:4] == ["0.00 0.00", "-0.00 -0.00", "-0.00 -0.00", "0.00 0.00"]
    _expect_same(template, states, None)


@pytest.mark.parametrize(
    ("format", "quantities"),
    [
        ("{n:.3f}", {"n": "norm(obs)"}),  # a vector function: state by state
        ("{n:.3f}", {"n": "mean(obs[0:2]) + obs[2]"}),
        ("{n:.3f}", {"n": "min(obs[0], obs[1], obs[2])"}),  # min of three
        ("{n:.3f}", {"n": "obs[0] * info['k']"}),  # info values that are ints
    ],
)
def test_templates_outside_the_column_path_give_the_same_sentences(format: str, quantities: dict[str, str]) -> None:
    template = StateTemplate(format, quantities)
    states = _states(np.random.default_rng(2), 50, 3)
    infos = [{"k": 3} for _ in states]
    _expect_same(template, states, infos)


@pytest.mark.parametrize(
    ("source", "bad", "reason"),
    [
        ("1 / obs[0]", 0.0, "ZeroDivisionError"),
        ("obs[0] % obs[0]", 0.0, "ZeroDivisionError"),
        ("sqrt(obs[0])", -1.0, "ValueError"),
        ("obs[0] ** 0.5", -4.0, "ValueError"),
        ("obs[0] ** 400", 10.0, "OverflowError"),
        ("obs[0] * 1e-300 * 1e300 * 1e300", 1e300, "inf"),
    ],
)
def test_a_state_that_cannot_be_described_is_named_by_its_row(source: str, bad: float, reason: str) -> None:
    template = StateTemplate("{q:.2f}", {"q": source})
    states = np.full((COLUMNS_FROM + 8, 1), 2.0)
    states[COLUMNS_FROM + 3, 0] = bad
    with pytest.raises(TemplateError) as batch_error:
        template.describe_many(states)
    with pytest.raises(TemplateError) as one_error:
        template.describe(states[COLUMNS_FROM + 3], {})
    assert batch_error.value.row == COLUMNS_FROM + 3
    assert str(batch_error.value) == str(one_error.value)
    assert reason in str(batch_error.value)


def test_a_missing_info_key_is_named_by_its_row() -> None:
    template = StateTemplate("{q:.2f}", {"q": "info['C_P'] * 2"})
    infos = [{"C_P": 0.1}] * COLUMNS_FROM + [{"drag": 0.3}]
    with pytest.raises(TemplateError, match="KeyError") as error:
        template.describe_many(np.zeros((len(infos), 2)), infos)
    assert error.value.row == COLUMNS_FROM


def test_small_batches_go_state_by_state_and_large_ones_by_columns() -> None:
    rng = np.random.default_rng(3)
    sizes = (1, COLUMNS_FROM - 1, COLUMNS_FROM, 100)
    assert [ARITHMETIC.by_columns(rows) for rows in sizes] == [False, False, True, True]
    for rows in sizes:  # the same sentences either way
        _expect_same(ARITHMETIC, _states(rng, rows, 4), [{"x": 0.5}] * rows)
    by_rows = StateTemplate("{q}", {"q": "sum(obs)"})  # a call the columns do not take: state by state always
    assert by_rows._columns is None and not by_rows.by_columns(100)


def test_sin_cos_and_exp_by_columns_equal_them_state_by_state() -> None:
    from linguafluid.spec.templates import StateTemplate

    template = StateTemplate(
        "{energy:.6f} {tilt:.6f}",
        {"energy": "500 * obs[1] ** 2 + 0.8333 * sin(3 * obs[0])", "tilt": "cos(obs[0]) * exp(-abs(obs[1]))"},
    )
    observations = np.random.default_rng(4).uniform(-1.2, 0.6, (64, 2))
    assert template.describe_many(observations) == [template.describe(o, {}) for o in observations]
