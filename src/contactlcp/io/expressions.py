"""Expressions of position in model files, e.g. ``gap = "x**2 / (2 * 0.1)"``.

An expression is parsed with :mod:`ast` and only a small, safe subset is allowed:
numbers, the coordinates ``x`` and ``y``, the constants ``pi`` and ``e``, the operators
``+ - * / ** %``, comparisons (giving 0/1 masks, combined with ``&`` and ``|``), and the
functions listed in :data:`FUNCTIONS`, each with exactly the number of positional
arguments of :data:`ARITY`. Nothing is ``eval``'d: the tree is checked, then walked
(without recursion) and evaluated on numpy arrays, so an expression is evaluated at all
nodes at once.

Evaluation is on copies of ``x`` and ``y`` and in floating point throughout (numbers are
numpy floats, never Python ints or floats): ``1/0`` is ``inf``, not an exception. A
result that is not finite at some point is an :class:`ExpressionError` naming the first
such point. Limits: :data:`MAX_LENGTH` characters, :data:`MAX_DEPTH` levels of nesting.
"""

from __future__ import annotations

import ast
import math
import operator
from collections import deque

import numpy as np

from contactlcp.errors import ModelError
from contactlcp.io.fields import quote

__all__ = ["compile_expression", "FUNCTIONS", "ARITY", "ExpressionError", "MAX_LENGTH",
           "MAX_DEPTH"]

#: the longest expression text accepted [characters]
MAX_LENGTH = 10_000
#: the deepest nesting accepted (parentheses around an operand, function calls, signs;
#: a chain ``a + b - c * d`` of binary operators is one level)
MAX_DEPTH = 100

FUNCTIONS = {
    "sqrt": np.sqrt, "abs": np.abs, "exp": np.exp, "log": np.log, "sin": np.sin,
    "cos": np.cos, "tan": np.tan, "minimum": np.minimum, "maximum": np.maximum,
    "where": np.where, "clip": np.clip,
}
#: the exact number of (positional) arguments of each function: numpy's optional
#: positional arguments (``out`` above all, which would write into an argument) are
#: never passed
ARITY = {"sqrt": 1, "abs": 1, "exp": 1, "log": 1, "sin": 1, "cos": 1, "tan": 1,
         "minimum": 2, "maximum": 2, "where": 3, "clip": 3}
_SIGNATURES = {"minimum": "minimum(a, b)", "maximum": "maximum(a, b)",
               "where": "where(condition, a, b)", "clip": "clip(a, lo, hi)"}
_CONSTANTS = {"pi": np.float64(np.pi), "e": np.float64(np.e)}
_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow, ast.Mod: operator.mod,
           ast.BitAnd: np.logical_and, ast.BitOr: np.logical_or}
_COMPARE = {ast.Lt: np.less, ast.LtE: np.less_equal, ast.Gt: np.greater,
            ast.GtE: np.greater_equal}
_UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos}


class ExpressionError(ModelError):
    """An expression that is not of the allowed form, or that cannot be evaluated to
    finite numbers; the message says what is wrong. A :class:`ModelError` (bad input),
    so that one escaping a caller is still reported as bad input."""


def _children(node: ast.AST) -> list[ast.AST]:
    """The operands of an (already checked) expression node, in evaluation order."""
    if isinstance(node, ast.BinOp):
        return [node.left, node.right]
    if isinstance(node, ast.UnaryOp):
        return [node.operand]
    if isinstance(node, ast.Compare):
        return [node.left, node.comparators[0]]
    if isinstance(node, ast.Call):
        return list(node.args)
    return []


def _check_node(node: ast.AST) -> None:
    """Reject one node outside the allowed subset (its operands are checked on their own)."""
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            raise ExpressionError(f"only numbers are allowed as constants, got "
                                  f"{quote(node.value)}")
        try:
            value = float(node.value)
        except OverflowError:
            value = math.inf
        if not math.isfinite(value):
            raise ExpressionError(f"the number {quote(node.value)} is too large (the "
                                  "largest is about 1.8e308)")
    elif isinstance(node, ast.Name):
        if node.id not in ("x", "y") and node.id not in _CONSTANTS:
            raise ExpressionError(f"unknown name {quote(node.id)}; use x, y, pi, e")
    elif isinstance(node, ast.BinOp):
        if type(node.op) not in _BINARY:
            raise ExpressionError(f"operator {type(node.op).__name__} is not allowed")
    elif isinstance(node, ast.UnaryOp):
        if type(node.op) not in _UNARY:
            raise ExpressionError(f"operator {type(node.op).__name__} is not allowed")
    elif isinstance(node, ast.Compare):
        if len(node.ops) != 1 or type(node.ops[0]) not in _COMPARE:
            raise ExpressionError("use one comparison (<, <=, >, >=) at a time; combine "
                                  "them with & and |")
    elif isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            name = getattr(node.func, "id", "?")
            raise ExpressionError(f"unknown function {quote(name)}; known: "
                                  f"{', '.join(sorted(FUNCTIONS))}")
        if node.keywords:
            raise ExpressionError("functions take positional arguments only")
        name, n = node.func.id, ARITY[node.func.id]
        if len(node.args) != n or any(isinstance(a, ast.Starred) for a in node.args):
            sig = _SIGNATURES.get(name, f"{name}(a)")
            raise ExpressionError(f"{name} takes exactly {n} argument"
                                  f"{'s' if n != 1 else ''}, {sig}; got {len(node.args)}")
    else:
        raise ExpressionError(f"{type(node).__name__} is not allowed in an expression")


def _postorder(root: ast.AST) -> list[ast.AST]:
    """The nodes of a checked tree, every operand before its operation (no recursion)."""
    out, stack = [], [(root, False)]
    while stack:
        node, ready = stack.pop()
        if ready:
            out.append(node)
            continue
        stack.append((node, True))
        stack.extend((child, False) for child in reversed(_children(node)))
    return out


def _check(tree: ast.Expression) -> list[ast.AST]:
    """Check every node (breadth first, before evaluating anything) and the nesting
    depth; the nodes in evaluation order."""
    todo = deque([tree.body])
    while todo:                         # breadth first: the outermost error is reported
        node = todo.popleft()
        _check_node(node)
        todo.extend(_children(node))
    program = _postorder(tree.body)
    depth: dict[int, int] = {}
    for node in program:
        kids = [depth[id(c)] for c in _children(node)]
        if isinstance(node, (ast.BinOp, ast.Compare)):
            d = max(kids[0], kids[1] + 1)   # a chain a + b + c is one level
        elif kids:
            d = max(kids) + 1
        else:
            d = 0
        if d > MAX_DEPTH:
            raise ExpressionError(f"nested more than {MAX_DEPTH} levels deep (parentheses, "
                                  "function calls, signs); simplify the expression")
        depth[id(node)] = d
    return program


def _evaluate(program: list[ast.AST], x: np.ndarray, y: np.ndarray):
    stack: list = []
    for node in program:
        if isinstance(node, ast.Constant):
            stack.append(np.float64(node.value))
        elif isinstance(node, ast.Name):
            stack.append(x if node.id == "x" else y if node.id == "y" else
                         _CONSTANTS[node.id])
        elif isinstance(node, ast.BinOp):
            b, a = stack.pop(), stack.pop()
            v = _BINARY[type(node.op)](a, b)
            logical = isinstance(node.op, (ast.BitAnd, ast.BitOr))
            stack.append(np.asarray(v, dtype=float) if logical else v)   # 0/1, not bool
        elif isinstance(node, ast.UnaryOp):
            stack.append(_UNARY[type(node.op)](stack.pop()))
        elif isinstance(node, ast.Compare):
            b, a = stack.pop(), stack.pop()
            stack.append(np.asarray(_COMPARE[type(node.ops[0])](a, b), dtype=float))
        else:  # ast.Call, with exactly ARITY arguments (checked)
            n = len(node.args)
            args = stack[len(stack) - n:]
            del stack[len(stack) - n:]
            stack.append(FUNCTIONS[node.func.id](*args))
    (value,) = stack
    return value


def compile_expression(text: str):
    """A function ``f(x, y) -> array`` from an expression text (see the module doc).

    Bad text raises :class:`ExpressionError` here; ``f`` raises it when the value is
    not finite at some point (naming the first one)."""
    if not isinstance(text, str):
        raise ExpressionError(f"an expression is text, got {quote(text)}")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"the expression has {len(text)} characters; at most "
                              f"{MAX_LENGTH} are allowed")
    if not text.strip():
        raise ExpressionError("empty; give an expression of x and y")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"not an expression: {exc.msg} in {quote(text)}") from None
    except (RecursionError, MemoryError, ValueError):
        raise ExpressionError("not an expression, or too long or too deeply nested for "
                              "the parser; simplify it") from None
    program = _check(tree)

    def f(x, y):
        x, y = np.broadcast_arrays(np.array(x, dtype=float), np.array(y, dtype=float))
        x, y = x.copy(), y.copy()             # never a view of the caller's arrays
        try:
            with np.errstate(all="ignore"):
                value = _evaluate(program, x, y)
            value = np.array(np.broadcast_to(np.asarray(value, dtype=float), x.shape))
        except (ArithmeticError, ValueError, TypeError, MemoryError) as exc:
            raise ExpressionError(f"cannot be evaluated: {exc}") from None
        bad = np.flatnonzero(~np.isfinite(value))
        if bad.size:
            i = int(bad[0])
            raise ExpressionError(f"the expression gives {value.flat[i]:g} at (x, y) = "
                                  f"({x.flat[i]:g}, {y.flat[i]:g})"
                                  + (f" (and at {bad.size - 1} more points)"
                                     if bad.size > 1 else ""))
        return value

    f.text = text
    return f
