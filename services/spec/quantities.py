"""Named quantities of a state and the words a proposal puts on them: a quantity's values over sample states, its
ladders of words (distance to a target, or level) with their edges placed over the samples, and how much of a proxy
reward the words or the quantities leave unexplained. `linguafluid.spec.proposals` builds candidate specs on them.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from linguafluid.spec.templates import LIMITS, StateTemplate, TemplateError

MAX_OBSERVATION_QUANTITIES = 6  # obs[i] quantities proposed where none are named
FAR_QUANTILE = 0.95  # the distance to a target that counts as far: robust to a few outlying samples

DISTANCE_WORDS = {
    3: ("at its target", "near its target", "far from its target"),
    5: ("at its target", "very near its target", "near its target", "far from its target", "very far from its target"),
    7: (
        "at its target",
        "very near its target",
        "near its target",
        "fairly near its target",
        "fairly far from its target",
        "far from its target",
        "very far from its target",
    ),
}
LEVEL_WORDS = {
    3: ("low", "moderate", "high"),
    5: ("very low", "low", "moderate", "high", "very high"),
    7: ("extremely low", "very low", "low", "moderate", "high", "very high", "extremely high"),
}
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]{0,63}$")
# a field's name and the longest suffix a proposal puts on it ("_words_value") within a template's key limit
FIELD_CHARS = LIMITS.key_chars - len("_words_value")


class ProposalError(ValueError):
    """The quantities or samples cannot make proposals (a malformed quantity, one that is constant)."""


@dataclass(frozen=True)
class Quantity:
    """A named number of a state: `expression` over obs/info/action, and the value it should reach, if any."""

    name: str
    expression: str
    target: float | None = None

    @property
    def field(self) -> str:
        """Its name as a template's field: `obs[2]` -> `obs_2`; its first FIELD_CHARS characters, so that the
        fields a proposal names after it (`<field>_words_value`) fit a template's key limit."""
        return re.sub(r"\W", "_", self.name).strip("_")[:FIELD_CHARS]

    @property
    def words(self) -> str:
        """How a sentence names it: `pole_angle` -> "pole angle", `obs[2]` -> "observation 2"."""
        match = re.fullmatch(r"obs\[(\d+)\]", self.name)
        return f"observation {match.group(1)}" if match else self.name.replace("_", " ")


def parse_quantity(text: str) -> Quantity:
    """`NAME=EXPR` or `NAME=EXPR@TARGET` (the CLI's `--quantity`)."""
    name, sep, rest = text.partition("=")
    if not sep or not _NAME.match(name.strip()):
        raise ProposalError(f"--quantity takes NAME=EXPR[@TARGET] with NAME a word of at most 64 characters: {text!r}")
    expression, at, target = rest.rpartition("@") if "@" in rest else (rest, "", "")
    try:
        value = float(target) if at else None
    except ValueError:
        raise ProposalError(f"quantity {name!r}: the target {target!r} is not a number") from None
    return Quantity(name.strip(), expression.strip(), value)


def observation_quantities(size: int) -> list[Quantity]:
    """Quantities from the observation alone where the user names none: `obs[i]`, levels without targets."""
    return [Quantity(f"obs[{i}]", f"obs[{i}]") for i in range(min(size, MAX_OBSERVATION_QUANTITIES))]


def quantity_values(
    quantities: Sequence[Quantity],
    observations: np.ndarray,
    infos: Sequence[Mapping],
    actions: np.ndarray | None = None,
) -> np.ndarray:
    """(samples, quantities): each quantity of each sample, through the template grammar's evaluator (`actions`:
    one per sample, where a quantity reads the action)."""
    names = [q.field for q in quantities]
    template = StateTemplate(" ".join(f"{{{name}}}" for name in names), {q.field: q.expression for q in quantities})
    per_row = actions if actions is not None else [None] * len(observations)
    try:
        rows = [
            template.values(obs, info, action) for obs, info, action in zip(observations, infos, per_row, strict=True)
        ]
    except TemplateError as error:
        raise ProposalError(str(error)) from None
    return np.array([[row[name] for name in names] for row in rows], dtype=np.float64)


def unexplained_by_groups(physical: np.ndarray, groups: Sequence[str]) -> float:
    """The share of `physical`'s variance left within groups (0: the groups explain it all)."""
    total = float(np.sum((physical - physical.mean()) ** 2))
    if total == 0.0:
        return 0.0
    index = {name: i for i, name in enumerate(dict.fromkeys(groups))}
    labels = np.array([index[g] for g in groups])
    means = np.bincount(labels, weights=physical) / np.bincount(labels)
    return float(np.sum((physical - means[labels]) ** 2)) / total


def unexplained_by_fit(physical: np.ndarray, values: np.ndarray) -> float:
    """1 - R^2 of a least-squares fit of `physical` on each quantity and its square."""
    # R^2 is the same for any scale of the proxy and of each quantity, so both are divided by their largest
    # magnitude first: a PDE's energy near 1e200 (controlgym's Fisher under random play) squared would overflow
    physical = _unit_scale(physical)
    values = np.apply_along_axis(_unit_scale, 0, np.asarray(values, dtype=np.float64).reshape(len(physical), -1))
    if not (np.isfinite(physical).all() and np.isfinite(values).all()):
        raise ProposalError("the quantities or the proxy reward are not finite on every sample state")
    total = float(np.sum((physical - physical.mean()) ** 2))
    if total == 0.0:
        return 0.0
    design = np.column_stack([np.ones(len(physical)), values, values**2])
    coefficients, *_ = np.linalg.lstsq(design, physical, rcond=None)
    return float(np.clip(np.sum((physical - design @ coefficients) ** 2) / total, 0.0, 1.0))


def _unit_scale(column: np.ndarray) -> np.ndarray:
    """`column` divided by its largest magnitude (unchanged where that is 0 or not finite)."""
    column = np.asarray(column, dtype=np.float64)
    largest = float(np.max(np.abs(column))) if column.size else 0.0
    return column / largest if 0.0 < largest < np.inf else column


@dataclass(frozen=True)
class Ladder:
    """One quantity's words at one granularity: the label over it, and its best and worst words."""

    expression: str  # the quantity the label is over (a distance to the target, or the quantity itself)
    edges: list[float]
    names: list[str]
    best: str
    worst: str


def ladder(quantity: Quantity, values: np.ndarray, physical: np.ndarray, words: int, placement: str) -> Ladder | None:
    shares = [i / words for i in range(1, words)]
    if quantity.target is not None:
        distance = np.abs(values - quantity.target)
        far = float(np.quantile(distance, FAR_QUANTILE))
        cuts = np.quantile(distance, shares) if placement == "quantiles" else np.array([far * f**2 for f in shares])
        edges = _strict_edges(cuts)
        if not edges:
            return None
        names = _spread_words(DISTANCE_WORDS[words], len(edges) + 1)
        expression = f"abs({quantity.expression} - ({quantity.target!r}))"
        return Ladder(expression, edges, names, best=names[0], worst=names[-1])
    if placement == "quantiles":
        cuts = np.quantile(values, shares)
    else:
        low, high = np.quantile(values, [1 - FAR_QUANTILE, FAR_QUANTILE])
        cuts = low + (high - low) * np.array(shares)
    edges = _strict_edges(cuts)
    if not edges:
        return None
    names = _spread_words(LEVEL_WORDS[words], len(edges) + 1)
    higher_is_better = correlation_sign(values, physical) >= 0
    best, worst = (names[-1], names[0]) if higher_is_better else (names[0], names[-1])
    return Ladder(quantity.expression, edges, names, best=best, worst=worst)


def _strict_edges(edges: np.ndarray) -> list[float]:
    """Quantile edges as strictly increasing floats (a quantity that takes few values gives repeated quantiles)."""
    kept: list[float] = []
    for edge in edges.tolist():
        if math.isfinite(edge) and (not kept or edge > kept[-1]):
            kept.append(float(edge))
    return kept


def _spread_words(words: Sequence[str], count: int) -> list[str]:
    """`count` of the words, spread from the first to the last (fewer bins than words where quantiles repeat)."""
    if count >= len(words):
        return list(words)
    return [words[round(i * (len(words) - 1) / (count - 1))] for i in range(count)]


def correlation_sign(values: np.ndarray, physical: np.ndarray) -> float:
    if np.ptp(values) == 0 or np.ptp(physical) == 0:
        return 0.0
    return float(np.sign(np.corrcoef(values, physical)[0, 1]))
