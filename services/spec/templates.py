"""State -> sentence: a small declarative template format, validated up front.

A template names quantities, each an arithmetic expression over the observation `obs`, the step's `info` and the
`action` that reached the state (e.g. `atan2(obs[1], obs[0])`, `info["C_P"] ** 2`, `mean(action ** 2)`), optional
binned labels over a quantity, and a format string:

    format: "{level} L2 = {l2:.2f}"
    quantities: {l2: 'info["observation_l2"]'}
    labels:
      level: {of: l2, edges: [0.2, 0.3], names: ["Level A", "Level B", "Level C"]}

Bin i holds edges[i-1] <= x < edges[i]; the first and last bins are open-ended. A NaN or infinite quantity is an
error, never a sentence: a broken state must not earn a reward. The action is the one passed to the env's `step`
(after SB3's clipping to a Box), as float64 numbers, flat (a Discrete action is `action[0]`); a state without one
(a reset's) cannot be described by a template that reads it.

Templates arrive over the network (the embedder's `POST /v1/specs`), so every part of one is bounded before anything
is compiled (by `linguafluid.spec.expressions`, the sandboxed compiler) or evaluated (`LIMITS`): expression length
and size, string constants only as `info` keys, float-only powers, the number of quantities and labels, the
format's length and its field widths. A template within the bounds describes a state in microseconds; anything
outside them is a `TemplateError` naming the part.
"""

from __future__ import annotations

import ast
import bisect
import math
import re
import string
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from linguafluid.spec.batch_template import ColumnTemplate, columnar, read_only_by_constant_key
from linguafluid.spec.expressions import (  # the compiler; its errors and limits are the template's too
    LIMITS,
    TemplateError,
    TemplateLimits,
    checked_expression,
    compile_expression,
    expression_function,
    reads,
)

__all__ = ["COLUMNS_FROM", "LIMITS", "BinnedLabel", "StateTemplate", "TemplateError", "TemplateLimits"]


# Batches of at least this many states are described by columns: below it numpy's fixed cost per operation is more
# than the states cost one by one (the pendulum template: 26 us by columns against 34 us one by one at 16 states).
COLUMNS_FROM = 12


@dataclass(frozen=True)
class BinnedLabel:
    of: str
    edges: tuple[float, ...]
    names: tuple[str, ...]

    def __post_init__(self) -> None:
        if len(self.names) != len(self.edges) + 1:
            raise TemplateError(f"label over {self.of!r}: {len(self.edges)} edges need {len(self.edges) + 1} names")
        if not all(math.isfinite(edge) for edge in self.edges):
            raise TemplateError(f"label over {self.of!r}: edges must be finite numbers, got {list(self.edges)}")
        if any(b <= a for a, b in zip(self.edges, self.edges[1:], strict=False)):
            raise TemplateError(f"label over {self.of!r}: edges must increase strictly, got {list(self.edges)}")

    def label(self, value: float) -> str:
        return self.names[bisect.bisect_right(self.edges, value)]


def _binned_label(name: str, spec: Mapping[str, Any]) -> BinnedLabel:
    if not isinstance(spec, Mapping):
        raise TemplateError(f"label {name!r} must be a mapping with 'of', 'edges' and 'names'")
    try:
        of, edges, names = spec["of"], spec["edges"], spec["names"]
    except KeyError as missing:
        raise TemplateError(f"label {name!r} needs 'of', 'edges' and 'names' (missing {missing})") from None
    if not isinstance(names, list | tuple) or not all(isinstance(n, str) for n in names):
        raise TemplateError(f"label {name!r}: names must be a list of strings")
    if len(names) > LIMITS.names_per_label:
        raise TemplateError(f"label {name!r}: {len(names)} names, limit {LIMITS.names_per_label}")
    if any(len(n) > LIMITS.name_chars for n in names):
        raise TemplateError(f"label {name!r}: a name is longer than {LIMITS.name_chars} characters")
    if not isinstance(edges, list | tuple) or not all(isinstance(e, int | float) for e in edges):
        raise TemplateError(f"label {name!r}: edges must be a list of numbers")
    return BinnedLabel(str(of), tuple(float(e) for e in edges), tuple(names))


_WIDTH = re.compile(r"\d+")


def _format_fields(format: str) -> set[str]:
    """The fields a format names, with each field's spec checked: no nested fields, no huge widths."""
    if not isinstance(format, str):
        raise TemplateError("format must be a string")
    if len(format) > LIMITS.format_chars:
        raise TemplateError(f"format has {len(format)} characters, limit {LIMITS.format_chars}")
    try:
        parsed = list(string.Formatter().parse(format))
    except ValueError as error:
        raise TemplateError(f"format {format!r}: {error}") from None
    fields = set()
    for _, field, spec, _ in parsed:
        if field is None:
            continue
        if "{" in (spec or ""):
            raise TemplateError(f"format field {field!r}: nested fields are not allowed")
        if any(int(width) > LIMITS.field_width for width in _WIDTH.findall(spec or "")):
            raise TemplateError(f"format field {field!r}: widths and precisions are limited to {LIMITS.field_width}")
        fields.add(field)
    return fields


class StateTemplate:
    def __init__(
        self, format: str, quantities: Mapping[str, str], labels: Mapping[str, Mapping[str, Any]] | None = None
    ) -> None:
        labels = labels or {}
        if len(quantities) > LIMITS.quantities:
            raise TemplateError(f"{len(quantities)} quantities, limit {LIMITS.quantities}")
        if len(labels) > LIMITS.labels:
            raise TemplateError(f"{len(labels)} labels, limit {LIMITS.labels}")
        for kind, keys in (("quantity", quantities), ("label", labels)):
            for key in keys:
                if len(key) > LIMITS.key_chars:
                    raise TemplateError(f"a {kind} name of {len(key)} characters, limit {LIMITS.key_chars}")
        self.format = format
        self.sources = dict(quantities)
        bodies = {name: checked_expression(name, source) for name, source in self.sources.items()}
        self.quantities = {name: compile_expression(name, self.sources[name], body) for name, body in bodies.items()}
        # and all of them in one call, for the common case (every value a finite float); anything else goes through
        # the per-quantity evaluators, which convert, check and name the quantity that failed
        self._together = expression_function(ast.Tuple(elts=list(bodies.values()), ctx=ast.Load()), "all", format)
        self.labels: dict[str, BinnedLabel] = {}
        for name, spec in labels.items():
            label = _binned_label(name, spec)
            if label.of not in self.quantities:
                raise TemplateError(f"label {name!r} is over unknown quantity {label.of!r}")
            if name in self.quantities:
                raise TemplateError(f"{name!r} is both a quantity and a label")
            self.labels[name] = label
        fields = _format_fields(format)
        known = set(self.quantities) | set(self.labels)
        if unknown := fields - known:
            raise TemplateError(f"format uses unknown fields {sorted(unknown)}; known: {sorted(known)}")
        if not fields:
            raise TemplateError("format must use at least one quantity or label")
        # Where every quantity reads obs only as obs[<int>], obs is read as a list of Python floats: a fifth faster
        # than numpy scalars (the service's batches arrive as lists), with the same float64 arithmetic.
        self._obs_as_list = all(read_only_by_constant_key(body, "obs", int) for body in bodies.values())
        self._action_as_list = all(read_only_by_constant_key(body, "action", int) for body in bodies.values())
        # whether a sentence depends on the step's info, and on its action, besides the observation (what the
        # trainer and the wrappers send; they ask each step)
        self.reads_info = any(reads(body, "info") for body in bodies.values())
        self.reads_action = any(reads(body, "action") for body in bodies.values())
        self._columns = (
            ColumnTemplate(
                format,
                bodies,
                {name: (label.of, label.edges, label.names) for name, label in self.labels.items()},
                lambda body, scope: expression_function(body, "columns", format, scope),
            )
            if columnar(bodies)
            else None
        )

    @classmethod
    def from_config(cls, config: Mapping[str, Any]) -> StateTemplate:
        return cls(config["format"], config.get("quantities", {}), config.get("labels"))

    def _prepared(self, obs: Any) -> Any:
        """float64 whatever the observation's dtype: a float32 observation in the trainer and its JSON copy at the
        service go through the same arithmetic and give the same sentence."""
        if self._obs_as_list and type(obs) is list:
            return obs
        obs = np.asarray(obs, dtype=np.float64)
        return obs.tolist() if self._obs_as_list and obs.ndim == 1 else obs

    def _prepared_action(self, action: Any) -> Any:
        """The action as float64 numbers, flat, whatever its dtype and shape (None where it is not read)."""
        if action is None or not self.reads_action:
            return None
        if self._action_as_list and type(action) is list:
            return action
        action = np.asarray(action, dtype=np.float64).ravel()
        return action.tolist() if self._action_as_list else action

    def values(self, obs: np.ndarray, info: Mapping[str, Any], action: Any = None) -> dict[str, float]:
        obs, action = self._prepared(obs), self._prepared_action(action)
        try:
            together = self._together(obs, info, action)
        except Exception:  # the per-quantity evaluators below say which quantity and why
            together = ()
        if len(together) == len(self.sources) and all(type(v) is float and math.isfinite(v) for v in together):
            return dict(zip(self.sources, together, strict=True))
        values = {name: evaluate(obs, info, action) for name, evaluate in self.quantities.items()}
        for name, value in values.items():
            if not math.isfinite(value):
                raise TemplateError(f"quantity {name!r} is {value}: the state cannot be described")
        return values

    def describe(self, obs: np.ndarray, info: Mapping[str, Any], action: Any = None) -> str:
        values: dict[str, Any] = self.values(obs, info, action)
        for name, label in self.labels.items():
            values[name] = label.label(values[label.of])
        try:
            return self.format.format(**values)
        except ValueError as error:  # a spec that does not fit the value, e.g. {x:d} of a float
            raise TemplateError(f"format {self.format!r}: {error}") from None

    def by_columns(self, rows: int) -> bool:
        """Whether `describe_many` writes a batch of `rows` states by columns: a template the columns allow, and a
        batch of COLUMNS_FROM states or more (below that, state by state is as fast). The sentences are the same."""
        return self._columns is not None and rows >= COLUMNS_FROM

    def describe_many(
        self, observations: Any, infos: Sequence[Mapping[str, Any]] | None = None, actions: Any = None
    ) -> list[str]:
        """The sentence of each state of a batch (`infos`, `actions`: one per state, or None for none), equal to
        `describe` of each: by columns where the template allows it, else state by state. A state that cannot be
        described is a TemplateError whose `row` names it."""
        observations = np.asarray(observations, dtype=np.float64)
        rows = len(observations)
        if actions is not None and self.reads_action:
            actions = np.asarray(actions, dtype=np.float64).reshape(rows, -1) if rows else None
        else:
            actions = None
        if self._columns is not None and self.by_columns(rows):
            by_columns = self._columns.describe(observations, infos, actions)
            if by_columns is not None:
                return by_columns
        sentences: list[str] = []
        for row, observation in enumerate(observations.tolist() if observations.ndim == 2 else observations):
            try:
                action = actions[row] if actions is not None else None
                sentences.append(self.describe(observation, infos[row] if infos is not None else {}, action))
            except TemplateError as error:
                raise TemplateError(str(error), row=row) from None
        return sentences
