"""A template over a batch of states at once: each quantity evaluated on columns of the batch, each label binned
with one `searchsorted`, each distinct sentence formatted once.

The batch path must give the very sentences the one-state path gives (a reward must not depend on how many states
arrived together), so it takes numpy only where IEEE 754 makes it bit-identical to Python's float (+ - * /, abs,
sqrt) and calls Python's own atan2, sin, cos, exp, **, %, min and max (of two) per element. Anything else (vector
functions such as norm over obs, info values that are not floats, a division by zero, a non-finite value anywhere)
makes it return None, and the caller describes the batch state by state, which names the state and the reason.
"""

from __future__ import annotations

import ast
import copy
import math
import operator
import string
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from linguafluid.spec.expressions import OperatorToCall, reads


class NotColumnar(Exception):
    """This batch (or this template) cannot be evaluated by columns; describe it state by state."""


def _per_element(function: Callable[[float, float], float]) -> Callable[[Any, Any], Any]:
    def apply(a: Any, b: Any) -> Any:
        if np.ndim(a) == 0 and np.ndim(b) == 0:
            return function(float(a), float(b))
        left, right = np.broadcast_arrays(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64))
        try:
            return np.array([function(x, y) for x, y in zip(left.tolist(), right.tolist(), strict=True)])
        except (ArithmeticError, ValueError) as error:  # math.pow's overflow or domain error: the scalar path says so
            raise NotColumnar from error

    return apply


def _per_element_of_one(function: Callable[[float], float]) -> Callable[[Any], Any]:
    """A one-argument math function by element: Python's own, so each element rounds as the one-state path does."""

    def apply(a: Any) -> Any:
        if np.ndim(a) == 0:
            return function(float(a))
        try:
            return np.array([function(x) for x in np.asarray(a, dtype=np.float64).ravel().tolist()]).reshape(
                np.shape(a)
            )
        except (ArithmeticError, ValueError) as error:
            raise NotColumnar from error

    return apply


def _two(function: Callable[[Any, Any], Any]) -> Callable[..., Any]:
    def apply(*args: Any) -> Any:
        if len(args) != 2:  # min(obs[0], obs[1], obs[2]) and min(<vector>) are left to the scalar path
            raise NotColumnar
        return function(*args)

    return apply


# Column versions of expressions._SCOPE's names, where numpy rounds exactly as Python's float does.
_SCOPE: dict[str, Any] = {
    "__builtins__": {},
    "atan2": _per_element(math.atan2),
    "_pow": _per_element(math.pow),
    "_mod": _per_element(operator.mod),  # the sign rules of Python's %, and its ZeroDivisionError
    "sqrt": np.sqrt,
    "sin": _per_element_of_one(math.sin),
    "cos": _per_element_of_one(math.cos),
    "exp": _per_element_of_one(math.exp),
    "abs": np.abs,
    "min": _two(_per_element(min)),  # Python's min keeps the first of 0.0 and -0.0; a SIMD minimum may not
    "max": _two(_per_element(max)),
}
_VECTOR_FUNCTIONS = {"norm", "mean", "sum"}


def _constant_index(node: ast.expr) -> int | str | None:
    """The key of obs[<int>] (negative ones too) or info["<key>"], else None."""
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant):
        value = node.operand.value
        return -value if type(value) is int else None  # (not a bool)
    if isinstance(node, ast.Constant):
        value = node.value
        return value if type(value) is int or type(value) is str else None
    return None


def read_only_by_constant_key(body: ast.expr, name: str, key_type: type) -> bool:
    """Whether `name` (obs or info) appears in a checked expression only as name[<constant of key_type>]."""
    keyed = {
        id(node.value)
        for node in ast.walk(body)
        if isinstance(node, ast.Subscript) and type(_constant_index(node.slice)) is key_type
    }
    return all(id(node) in keyed for node in ast.walk(body) if isinstance(node, ast.Name) and node.id == name)


def columnar(bodies: Mapping[str, ast.expr]) -> bool:
    """Whether checked expressions read obs and action only as obs[<int>] and action[<int>], info only as
    info["<key>"], and call no vector function: then each quantity is a function of a few scalars, and columns of
    them give the same values."""
    return all(
        not any(isinstance(node, ast.Name) and node.id in _VECTOR_FUNCTIONS for node in ast.walk(body))
        and read_only_by_constant_key(body, "obs", int)
        and read_only_by_constant_key(body, "action", int)
        and read_only_by_constant_key(body, "info", str)
        for body in bodies.values()
    )


def _positional(format: str, fields: Sequence[str]) -> str:
    """The format with its named fields numbered by `fields`, so a row's values go in by position."""
    parts = []
    for literal, field, spec, conversion in string.Formatter().parse(format):
        parts.append(literal.replace("{", "{{").replace("}", "}}"))
        if field is not None:
            conversion = f"!{conversion}" if conversion else ""
            parts.append("{" + str(fields.index(field)) + conversion + (f":{spec}" if spec else "") + "}")
    return "".join(parts)


class ColumnTemplate:
    """A StateTemplate's batch path, compiled once. `describe(observations, infos)` gives the batch's sentences, or
    None where the batch must go state by state."""

    def __init__(
        self,
        format: str,
        bodies: Mapping[str, ast.expr],
        labels: Mapping[str, tuple[str, tuple[float, ...], tuple[str, ...]]],
        lambda_of: Callable[[ast.expr, dict[str, Any]], Callable[..., Any]],
    ) -> None:
        by_element = OperatorToCall(ast.Mod, "_mod")
        self.quantities = {
            name: lambda_of(ast.fix_missing_locations(by_element.visit(copy.deepcopy(body))), _SCOPE)
            for name, body in bodies.items()
        }
        self.keys = sorted(
            {
                str(node.slice.value)
                for body in bodies.values()
                for node in ast.walk(body)
                if isinstance(node, ast.Subscript)
                and isinstance(node.value, ast.Name)
                and node.value.id == "info"
                and isinstance(node.slice, ast.Constant)  # (the grammar admits no other key)
            }
        )
        self.labels = {name: (of, np.array(edges), names) for name, (of, edges, names) in labels.items()}
        self.fields = list(dict.fromkeys(f for _, f, _, _ in string.Formatter().parse(format) if f is not None))
        self.format = _positional(format, self.fields).format
        # a sentence of labels only is one of a few: format each once (numbers are formatted per state, since
        # 0.0 == -0.0 as keys but not as text)
        self.labels_only = all(field in self.labels for field in self.fields)
        self.reads_action = any(reads(body, "action") for body in bodies.values())

    def _info_columns(self, infos: Sequence[Mapping[str, Any]] | None, rows: int) -> dict[str, np.ndarray]:
        if not self.keys:
            return {}
        if infos is None or len(infos) != rows:
            raise NotColumnar
        columns = {}
        for key in self.keys:
            try:
                values = [info[key] for info in infos]
            except (KeyError, TypeError) as error:
                raise NotColumnar from error
            if not all(isinstance(v, float | np.floating) for v in values):  # ints and arrays: the scalar path
                raise NotColumnar
            columns[key] = np.array(values, dtype=np.float64)
        return columns

    def describe(
        self, observations: np.ndarray, infos: Sequence[Mapping[str, Any]] | None, actions: np.ndarray | None = None
    ) -> list[str] | None:
        if observations.ndim != 2 or (self.reads_action and (actions is None or len(actions) != len(observations))):
            return None  # no actions to read: the state-by-state path names the quantity that needs them
        rows = len(observations)
        try:
            info = self._info_columns(infos, rows)
            obs = observations.T  # obs[i] is the i-th column
            action = actions.T if self.reads_action and actions is not None else None
            with np.errstate(all="ignore"):
                values = {}
                for name, function in self.quantities.items():
                    column = np.broadcast_to(np.asarray(function(obs, info, action), dtype=np.float64), (rows,))
                    if not np.isfinite(column).all():
                        return None
                    values[name] = column
            by_field = []
            for field in self.fields:
                if field in self.labels:
                    of, edges, names = self.labels[field]
                    by_field.append([names[i] for i in np.searchsorted(edges, values[of], side="right").tolist()])
                else:
                    by_field.append(values[field].tolist())
            if not self.labels_only:
                return [self.format(*row) for row in zip(*by_field, strict=True)]
            sentences: dict[tuple[Any, ...], str] = {}
            return [
                sentences[row] if row in sentences else sentences.setdefault(row, self.format(*row))
                for row in zip(*by_field, strict=True)
            ]
        except (NotColumnar, ArithmeticError, IndexError, KeyError, TypeError, ValueError):
            return None
