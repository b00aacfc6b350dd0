"""Direct evaluation of a condition tree: the reference semantics, without generating code.

Walks the tree with the shared semantics (docs/ARCHITECTURE.md): short-circuit ``&&``/``||``,
real ``/``, C's ``%``; robot fields are read with ``getattr`` (or from a mapping), names can
never begin with ``_``, and no Python code is ever compiled. Errors (a missing field, division
by zero, an undeclared constant) raise :class:`ConditionRuntimeError` with the node's offsets.
"""

from __future__ import annotations

import operator
from collections.abc import Mapping

from fsc.conditions.context import ConditionContext
from fsc.conditions.errors import ConditionRuntimeError
from fsc.conditions.functions import BUILTIN_FUNCTIONS
from fsc.conditions.nodes import Binary, Call, Expr, Literal, Name, Unary
from fsc.conditions.runtime import _fsc_mod

_MISSING = object()

_BINARY = {
    "==": operator.eq, "!=": operator.ne, "<": operator.lt, "<=": operator.le,
    ">": operator.gt, ">=": operator.ge, "+": operator.add, "-": operator.sub,
    "*": operator.mul, "/": operator.truediv, "%": _fsc_mod,
}


def evaluate(expr: Expr | None, robot, context: ConditionContext | None = None,
             functions: Mapping | None = None, state=None):
    """The value of ``expr`` for ``robot`` (None: an empty condition, True).

    ``robot``: an object with attributes (nested for dotted fields) or a mapping, by dotted
    name (``{"ball.distance": 1.0}``) or nested (``{"ball": {"distance": 1.0}}``).
    ``functions``: Python implementations of the platform's own functions. ``state``: what
    ``state.time`` and ``state.steps`` read (an object or mapping with ``time`` and
    ``steps``)."""
    if expr is None:
        return True
    try:
        return _Evaluator(robot, context or ConditionContext(), functions or {},
                          state).value(expr)
    except RecursionError:
        raise ConditionRuntimeError("the condition is nested too deeply to evaluate",
                                    expr.start, expr.end, "too-deep") from None


def read_field(robot, parts: tuple[str, ...]):
    """``robot.a.b`` for parts ``("a", "b")``, from an object or a mapping; _MISSING if absent."""
    if isinstance(robot, Mapping):
        flat = robot.get(".".join(parts), _MISSING)
        if flat is not _MISSING:
            return flat
    value = robot
    for part in parts:
        if part.startswith("_"):  # never reached from parsed trees; defence in depth
            return _MISSING
        if isinstance(value, Mapping):
            value = value.get(part, _MISSING)
        else:
            value = getattr(value, part, _MISSING)
        if value is _MISSING:
            return _MISSING
    return value


class _Evaluator:
    def __init__(self, robot, context: ConditionContext, functions: Mapping, state=None
                 ) -> None:
        self.robot = robot
        self.ctx = context
        self.functions = functions
        self.state = state

    def value(self, node: Expr):
        if isinstance(node, Binary):
            op = node.op
            if op == "&&":
                return self.value(node.left) and self.value(node.right)
            if op == "||":
                return self.value(node.left) or self.value(node.right)
            left, right = self.value(node.left), self.value(node.right)
            try:
                return _BINARY[op](left, right)
            except ZeroDivisionError:
                raise ConditionRuntimeError(f"division by zero in '{op}'", node.start,
                                            node.end, "division-by-zero") from None
            except TypeError as exc:
                raise ConditionRuntimeError(f"cannot apply '{op}': {exc}", node.start,
                                            node.end, "type-mismatch") from None
        if isinstance(node, Literal):
            return node.value
        if isinstance(node, Name):
            return self.name(node)
        if isinstance(node, Unary):
            operand = self.value(node.operand)
            if node.op == "!":
                return not operand
            return -operand if node.op == "-" else +operand
        return self.call(node)

    def name(self, node: Name):
        if node.is_robot:
            value = read_field(self.robot, node.parts[1:])
            if value is _MISSING:
                raise ConditionRuntimeError(f"the robot has no field '{node.dotted}'",
                                            node.start, node.end, "missing-field")
            return value
        if node.parts[0] == "state" and len(node.parts) == 2:
            value = _MISSING if self.state is None else read_field(self.state, node.parts[1:])
            if value is _MISSING:
                raise ConditionRuntimeError(f"'{node.dotted}' has no value here: no state "
                                            "clock was given", node.start, node.end,
                                            "missing-field")
            return value
        const = self.ctx.constants.get(node.dotted)
        if const is None:
            raise ConditionRuntimeError(f"'{node.dotted}' has no value: declare it as a design "
                                        "constant or use a platform that defines it",
                                        node.start, node.end, "unknown-constant")
        return const.value

    def call(self, node: Call):
        args = [self.value(a) for a in node.args]
        decl = self.ctx.functions.get(node.func)
        if decl is None or decl.builtin:
            builtin = BUILTIN_FUNCTIONS.get(node.func)
            impl = builtin.implementation if builtin is not None else None
        else:
            impl = None
        if impl is None:
            impl = self.functions.get(node.func)
        if impl is None:
            raise ConditionRuntimeError(f"function '{node.func}' has no Python implementation",
                                        node.start, node.end, "missing-function")
        return impl(*args)
