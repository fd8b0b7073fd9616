"""The sandboxed compiler of a template's quantities: an arithmetic expression over the observation `obs`, the
step's `info` and the `action` that reached the state (e.g. `atan2(obs[1], obs[0])`, `info["C_P"] ** 2`,
`mean(action ** 2)`), checked node by node against `LIMITS` before it is
compiled, then compiled to a function that can reach only the functions named here and float-only powers. A
template (`linguafluid.spec.templates`) is built of them.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np


class TemplateError(ValueError):
    """The template is malformed, or a state cannot be described by it (`row`: which state of a batch)."""

    def __init__(self, message: str, row: int | None = None) -> None:
        super().__init__(message)
        self.row = row


@dataclass(frozen=True)
class TemplateLimits:
    """What one template may hold: generous for any task here (the largest shipped template uses 2 quantities,
    2 labels of 9 names, 60-character expressions), small enough that a hostile one costs nothing."""

    expression_chars: int = 400
    expression_nodes: int = 120
    quantities: int = 16
    labels: int = 16
    names_per_label: int = 64
    name_chars: int = 200  # a label's words ("nearly upright")
    key_chars: int = 64  # the name of a quantity or a label (a format field), e.g. "deviation"
    format_chars: int = 1000
    field_width: int = 40  # widths and precisions inside a format field, e.g. {x:8.3f}


LIMITS = TemplateLimits()

_FUNCTIONS: dict[str, Callable[..., float]] = {
    "atan2": math.atan2,
    "sqrt": math.sqrt,
    "sin": math.sin,
    "cos": math.cos,
    "exp": math.exp,
    "abs": abs,
    "min": min,
    "max": max,
    "norm": lambda v: float(np.linalg.norm(v)),
    "mean": lambda v: float(np.mean(v)),
    "sum": lambda v: float(np.sum(v)),
}
_NAMES = ("obs", "info", "action")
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


def expression_function(
    body: ast.expr, name: str, source: str, scope: dict[str, Any] | None = None
) -> Callable[..., Any]:
    """`lambda obs, info, action: <body>`, compiled with only the allowed functions in its globals (no builtins):
    `_SCOPE`, or the column versions of the same names."""
    arguments = ast.arguments(
        posonlyargs=[], args=[ast.arg(name) for name in _NAMES], kwonlyargs=[], kw_defaults=[], defaults=[]
    )
    tree = ast.fix_missing_locations(ast.Expression(body=ast.Lambda(args=arguments, body=body)))
    try:
        return eval(compile(tree, f"<quantity {name}>", "eval"), _SCOPE if scope is None else scope)
    except (RecursionError, MemoryError, ValueError) as error:
        raise TemplateError(f"quantity {name!r}: cannot compile {source!r}: {type(error).__name__}") from None


def checked_expression(name: str, source: str) -> ast.expr:
    """One quantity's expression, checked (only arithmetic, indexing of obs/info/action, the functions above; within
    LIMITS; no part that fails for every state) and with `**` in floating point."""
    if not isinstance(source, str):
        raise TemplateError(f"quantity {name!r}: the expression must be a string")
    if len(source) > LIMITS.expression_chars:
        raise TemplateError(
            f"quantity {name!r}: the expression has {len(source)} characters, limit {LIMITS.expression_chars}"
        )
    try:
        tree = ast.parse(source, mode="eval")
    except (SyntaxError, RecursionError, MemoryError) as error:  # too deeply nested is a RecursionError
        reason = error.msg if isinstance(error, SyntaxError) else "too deeply nested"
        raise TemplateError(f"quantity {name!r}: cannot parse {source!r}: {reason}") from None
    nodes = list(ast.walk(tree))
    if len(nodes) > LIMITS.expression_nodes:
        raise TemplateError(f"quantity {name!r}: {len(nodes)} syntax nodes, limit {LIMITS.expression_nodes}")
    # A string constant is only an info key (info["C_P"]): "a" * 10**9 or a string repeated by an int is refused.
    keys = {id(node.slice) for node in nodes if isinstance(node, ast.Subscript)}
    for node in nodes:
        if isinstance(node, ast.Constant) and not (
            (isinstance(node.value, int | float) and not isinstance(node.value, bool))
            or (isinstance(node.value, str) and id(node) in keys)
        ):
            raise TemplateError(f"quantity {name!r}: the constant {node.value!r} is not allowed (numbers, info keys)")
        if not isinstance(node, _ALLOWED_NODES):
            raise TemplateError(f"quantity {name!r}: {type(node).__name__} is not allowed in {source!r}")
        if isinstance(node, ast.Name) and node.id not in _NAMES and node.id not in _FUNCTIONS:
            known = ", ".join((*_NAMES, *_FUNCTIONS))
            raise TemplateError(f"quantity {name!r}: unknown name {node.id!r} (use {known})")
        if isinstance(node, ast.Call) and not (isinstance(node.func, ast.Name) and node.func.id in _FUNCTIONS):
            raise TemplateError(f"quantity {name!r}: only {', '.join(_FUNCTIONS)} may be called")
    body = OperatorToCall(ast.Pow, "_pow").visit(tree).body
    expression_function(body, name, source)  # compiles, or says why not
    try:
        _check_constant_parts(body)
    except (ArithmeticError, TypeError, ValueError) as error:  # 9**9**9, 1/0, sqrt(-1) fail for every state
        raise TemplateError(f"quantity {name!r}: {source!r} fails for every state: {type(error).__name__}") from None
    return body


def reads(body: ast.expr, name: str) -> bool:
    """Whether a checked expression reads `name` (obs, info or action)."""
    return any(isinstance(node, ast.Name) and node.id == name for node in ast.walk(body))


def no_action_error(name: str) -> TemplateError:
    return TemplateError(f"quantity {name!r} reads the action, and this state comes without one (send the actions)")


def compile_expression(
    name: str, source: str, body: ast.expr | None = None
) -> Callable[[np.ndarray, Mapping[str, Any], Any], float]:
    """A safe evaluator for one quantity (`body`: its checked expression, where already made), compiled once:
    calling it costs a few microseconds (eval() per state cost about ten times more); a failure is a TemplateError
    naming the quantity. Its action may be None where the quantity does not read it."""
    body = body if body is not None else checked_expression(name, source)
    function = expression_function(body, name, source)
    reads_action = reads(body, "action")

    def evaluate(obs: np.ndarray, info: Mapping[str, Any], action: Any = None) -> float:
        if action is None and reads_action:
            raise no_action_error(name)
        try:
            value = function(obs, info, action)
            if not isinstance(value, float | int) and np.ndim(value) != 0:  # plain numbers skip numpy's dispatch
                raise TypeError(f"the value has shape {np.shape(value)}, not a scalar")
            return float(value)
        except (KeyError, IndexError, TypeError, ValueError, ZeroDivisionError, OverflowError) as error:
            raise TemplateError(f"quantity {name!r} = {source}: {type(error).__name__}: {error}") from None

    return evaluate


def _check_constant_parts(body: ast.expr) -> None:
    """Evaluate every part of an expression that reads none of obs, info, action (bounded: the expression is small)."""
    for node in ast.walk(body):
        if isinstance(node, ast.BinOp | ast.UnaryOp | ast.Call) and not any(
            isinstance(n, ast.Name) and n.id in _NAMES for n in ast.walk(node)
        ):
            part = ast.fix_missing_locations(ast.Expression(body=node))
            eval(compile(part, "<constant>", "eval"), _SCOPE)


def _float_power(base: Any, exponent: Any) -> Any:
    """`**` in floating point: an overflow raises at once instead of building a huge integer (9**9**9 would hang).
    Over a vector (`obs ** 2`, for `mean(obs ** 2)`) element by element, each by Python's own pow."""
    if np.ndim(base) == 0 and np.ndim(exponent) == 0:
        return math.pow(float(base), float(exponent))
    left, right = np.broadcast_arrays(np.asarray(base, dtype=np.float64), np.asarray(exponent, dtype=np.float64))
    powers = [math.pow(x, y) for x, y in zip(left.ravel().tolist(), right.ravel().tolist(), strict=True)]
    return np.array(powers).reshape(left.shape)


_SCOPE: dict[str, Any] = {"__builtins__": {}, **_FUNCTIONS, "_pow": _float_power}  # what a quantity can reach


class OperatorToCall(ast.NodeTransformer):
    """Rewrites every `a <operator> b` as `function(a, b)`: how a quantity's powers stay in floating point (`_pow`),
    and how its remainders are taken element by element over columns (`_mod`, linguafluid.spec.batch_template)."""

    def __init__(self, operator: type[ast.operator], function: str) -> None:
        self.operator, self.function = operator, function

    def visit_BinOp(self, node: ast.BinOp) -> ast.AST:
        self.generic_visit(node)
        if isinstance(node.op, self.operator):
            return ast.Call(func=ast.Name(id=self.function, ctx=ast.Load()), args=[node.left, node.right], keywords=[])
        return node
