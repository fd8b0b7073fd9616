"""State -> sentence: a small declarative template format, validated up front.

A template names quantities, each an arithmetic expression over the observation `obs` and the step's `info`
(e.g. `atan2(obs[1], obs[0])`, `info["C_P"] ** 2`), optional binned labels over a quantity, and a format string:

    format: "{level} L2 = {l2:.2f}"
    quantities: {l2: 'info["observation_l2"]'}
    labels:
      level: {of: l2, edges: [0.2, 0.3], names: ["Level A", "Level B", "Level C"]}

Bin i holds edges[i-1] <= x < edges[i]; the first and last bins are open-ended. A NaN or infinite quantity is an
error, never a sentence: a broken state must not earn a reward.
"""

from __future__ import annotations

import ast
import bisect
import math
import string
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np


class TemplateError(ValueError):
    """The template is malformed, or a state cannot be described by it."""


_FUNCTIONS: dict[str, Callable[..., float]] = {
    "atan2": math.atan2,
    "sqrt": math.sqrt,
    "abs": abs,
    "min": min,
    "max": max,
    "norm": lambda v: float(np.linalg.norm(v)),
    "mean": lambda v: float(np.mean(v)),
    "sum": lambda v: float(np.sum(v)),
}
_NAMES = ("obs", "info")
_ALLOWED_NODES = (
    ast.Expression,
    ast.BinOp,
    ast.UnaryOp,
    ast.Call,
    ast.Name,
    ast.Load,
    ast.Constant,
    ast.Subscript,
    ast.Slice,
    ast.Add,
    ast.Sub,
    ast.Mult,
    ast.Div,
    ast.Pow,
    ast.Mod,
    ast.USub,
    ast.UAdd,
)


def compile_expression(name: str, source: str) -> Callable[[np.ndarray, Mapping[str, Any]], float]:
    """A safe evaluator for one quantity: only arithmetic, indexing of obs/info, and the functions above."""
    try:
        tree = ast.parse(source, mode="eval")
    except SyntaxError as error:
        raise TemplateError(f"quantity {name!r}: cannot parse {source!r}: {error.msg}") from None
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED_NODES):
            raise TemplateError(f"quantity {name!r}: {type(node).__name__} is not allowed in {source!r}")
        if isinstance(node, ast.Name) and node.id not in _NAMES and node.id not in _FUNCTIONS:
            raise TemplateError(f"quantity {name!r}: unknown name {node.id!r} (use obs, info, {', '.join(_FUNCTIONS)})")
        if isinstance(node, ast.Call) and not (isinstance(node.func, ast.Name) and node.func.id in _FUNCTIONS):
            raise TemplateError(f"quantity {name!r}: only {', '.join(_FUNCTIONS)} may be called")
    # One function per quantity, compiled once: `lambda obs, info: <expression>`, with only the allowed functions
    # in its globals (no builtins). Calling it costs a few microseconds; eval() per state cost about ten times more.
    body = _FloatPower().visit(tree).body
    arguments = ast.arguments(
        posonlyargs=[], args=[ast.arg("obs"), ast.arg("info")], kwonlyargs=[], kw_defaults=[], defaults=[]
    )
    function_tree = ast.fix_missing_locations(ast.Expression(body=ast.Lambda(args=arguments, body=body)))
    scope: dict[str, Any] = {"__builtins__": {}, **_FUNCTIONS, "_pow": _float_power}
    function = eval(compile(function_tree, f"<quantity {name}>", "eval"), scope)

    def evaluate(obs: np.ndarray, info: Mapping[str, Any]) -> float:
        try:
            value = function(obs, info)
            if not isinstance(value, float | int) and np.ndim(value) != 0:  # plain numbers skip numpy's dispatch
                raise TypeError(f"the value has shape {np.shape(value)}, not a scalar")
            return float(value)
        except (KeyError, IndexError, TypeError, ValueError, ZeroDivisionError, OverflowError) as error:
            raise TemplateError(f"quantity {name!r} = {source}: {type(error).__name__}: {error}") from None

    return evaluate


def _float_power(base: Any, exponent: Any) -> float:
    """`**` in floating point: an overflow raises at once instead of building a huge integer (9**9**9 would hang)."""
    return math.pow(float(base), float(exponent))


class _FloatPower(ast.NodeTransformer):
    def visit_BinOp(self, node: ast.BinOp) -> ast.AST:
        self.generic_visit(node)
        if isinstance(node.op, ast.Pow):
            return ast.Call(func=ast.Name(id="_pow", ctx=ast.Load()), args=[node.left, node.right], keywords=[])
        return node


@dataclass(frozen=True)
class BinnedLabel:
    of: str
    edges: tuple[float, ...]
    names: tuple[str, ...]

    def __post_init__(self) -> None:
        if len(self.names) != len(self.edges) + 1:
            raise TemplateError(f"label over {self.of!r}: {len(self.edges)} edges need {len(self.edges) + 1} names")
        if any(b <= a for a, b in zip(self.edges, self.edges[1:], strict=False)):
            raise TemplateError(f"label over {self.of!r}: edges must increase strictly, got {list(self.edges)}")

    def label(self, value: float) -> str:
        return self.names[bisect.bisect_right(self.edges, value)]


class StateTemplate:
    def __init__(
        self, format: str, quantities: Mapping[str, str], labels: Mapping[str, Mapping[str, Any]] | None = None
    ) -> None:
        self.format = format
        self.sources = dict(quantities)
        self.quantities = {name: compile_expression(name, source) for name, source in quantities.items()}
        self.labels: dict[str, BinnedLabel] = {}
        for name, spec in (labels or {}).items():
            try:
                label = BinnedLabel(spec["of"], tuple(float(e) for e in spec["edges"]), tuple(spec["names"]))
            except KeyError as missing:
                raise TemplateError(f"label {name!r} needs 'of', 'edges' and 'names' (missing {missing})") from None
            if label.of not in self.quantities:
                raise TemplateError(f"label {name!r} is over unknown quantity {label.of!r}")
            if name in self.quantities:
                raise TemplateError(f"{name!r} is both a quantity and a label")
            self.labels[name] = label
        fields = {f for _, f, _, _ in string.Formatter().parse(format) if f is not None}
        known = set(self.quantities) | set(self.labels)
        if unknown := fields - known:
            raise TemplateError(f"format uses unknown fields {sorted(unknown)}; known: {sorted(known)}")
        if not fields:
            raise TemplateError("format must use at least one quantity or label")

    @classmethod
    def from_config(cls, config: Mapping[str, Any]) -> StateTemplate:
        return cls(config["format"], config.get("quantities", {}), config.get("labels"))

    def values(self, obs: np.ndarray, info: Mapping[str, Any]) -> dict[str, float]:
        values = {name: evaluate(obs, info) for name, evaluate in self.quantities.items()}
        for name, value in values.items():
            if not math.isfinite(value):
                raise TemplateError(f"quantity {name!r} is {value}: the state cannot be described")
        return values

    def describe(self, obs: np.ndarray, info: Mapping[str, Any]) -> str:
        values: dict[str, Any] = self.values(obs, info)
        for name, label in self.labels.items():
            values[name] = label.label(values[label.of])
        return self.format.format(**values)
