"""Translate a checked condition to Python or C++ source with the shared semantics.

Both translators first type-check the tree against the context (:func:`infer_types` raises
:class:`ConditionError` on any error), so nothing unchecked is ever translated, and then print
it with the *target's* precedence table: the tree has C's precedence, Python's differs (``not``
binds looser than ``==``; comparisons chain), so parentheses are added exactly where the target
needs them to keep the tree's meaning.

Semantics (docs/ARCHITECTURE.md): ``/`` is real division; ``%`` truncates toward zero on ints
and is ``fmod`` on floats; ``&&``/``||`` short-circuit; ints are 64-bit; constants are inlined.

C++ output assumes the robot is an object ``robot`` whose fields are members
(``robot.ball.distance``) of type ``bool``, ``std::int64_t`` or ``double``, and that
``<cmath>``, ``<cstdint>``, ``<cstdlib>`` and ``<algorithm>`` are included. Python output: see
:mod:`fsc.conditions.runtime` for the names it refers to.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from fsc.conditions.analysis import infer_types
from fsc.conditions.context import CLOCK_NAMES, DYNAMIC, FLOAT, INT, ConditionContext
from fsc.conditions.errors import ConditionError
from fsc.conditions.functions import BUILTIN_FUNCTIONS
from fsc.conditions.nodes import COMPARISON, LOGICAL, Binary, Call, Expr, Literal, Name, Unary
from fsc.conditions.runtime import runtime_globals

# Binding strength, weakest first; ATOM for names, literals and calls.
_PY_PREC = {"||": 1, "&&": 2, "!": 3, "==": 4, "!=": 4, "<": 4, "<=": 4, ">": 4, ">=": 4,
            "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
_CPP_PREC = {"||": 1, "&&": 2, "==": 3, "!=": 3, "<": 4, "<=": 4, ">": 4, ">=": 4,
             "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
_UNARY = 7
_ATOM = 9
_PY_OPS = {"||": "or", "&&": "and"}
_INT_ARITHMETIC = frozenset({"+", "-", "*", "%"})


StateNames = Mapping[str, str]
"""How a target reads ``state.time`` and ``state.steps`` (SPEC section 8.1): ``"time"`` and
``"steps"`` -> an expression of the target (emitted as an atom, so it is parenthesised when
it is not one). Default: ``state.time`` / ``state.steps``, read from an object ``state``."""


def to_python(expr: Expr, context: ConditionContext, *,
              state_names: StateNames | None = None, condition: bool = True) -> str:
    """Python source of ``expr`` (one expression; names it uses: fsc.conditions.runtime).
    ``condition=False``: an expression of any type (an action parameter)."""
    return _emit(_Python, expr, context, state_names, condition)


def to_cpp(expr: Expr, context: ConditionContext, *,
           state_names: StateNames | None = None, condition: bool = True) -> str:
    """C++17 source of ``expr`` (one expression over ``robot``); ``condition`` as for
    :func:`to_python`."""
    return _emit(_Cpp, expr, context, state_names, condition)


def uses_state(expr: Expr | None) -> bool:
    """True when ``expr`` reads ``state.time`` or ``state.steps``."""
    from fsc.conditions.nodes import walk

    return expr is not None and any(
        isinstance(n, Name) and n.parts[0] == "state" and len(n.parts) == 2
        and n.parts[1] in CLOCK_NAMES for n in walk(expr))


def _emit(printer: type[_Printer], expr: Expr, context: ConditionContext,
          state_names: StateNames | None = None, condition: bool = True) -> str:
    # raises on any error, "too-deep" included
    types = infer_types(expr, context, condition=condition)
    try:
        out = printer(types, context)
        if state_names is not None:
            out.state_names = state_names
        return out.emit(expr)[0]
    except RecursionError:
        raise ConditionError("the condition is nested too deeply to translate", expr.start,
                             expr.end, "too-deep") from None


def compile_condition(expr: Expr | None, context: ConditionContext,
                      functions: Mapping[str, Callable] | None = None) -> Callable:
    """A Python function ``f(robot) -> value`` for a condition (None: always true).

    The source comes from :func:`to_python` of a checked tree, and runs in
    :func:`runtime_globals` without Python's built-ins."""
    if expr is None:
        return lambda robot: True
    source = f"lambda robot: {to_python(expr, context)}"
    declared = [n for n, f in context.functions.items() if not f.builtin]
    namespace = runtime_globals(functions, declared)
    return eval(compile(source, "<condition>", "eval"), namespace)  # noqa: S307 - checked


def to_ecmascript(expr: Expr, context: ConditionContext | None = None, *,
                  state_names: StateNames | None = None) -> str:
    """ECMAScript source of a condition tree, fully parenthesised (SCXML export).

    The shared semantics hold in JavaScript as written: ``/`` is real division, ``%``
    truncates toward zero with the sign of the dividend (C's ``fmod``), ``&&``/``||``
    short-circuit, and ``==`` compares int with float by value. Names are read as written:
    ``robot.ball.distance`` from the ``robot`` object, constants from their ``<data>``;
    ``state.time`` and ``state.steps`` as ``state_names`` spells them (the export's clock
    variables of the state that holds the condition; default: read from an object ``state``).
    Functions are spelt as their :class:`~fsc.conditions.functions.FunctionDecl` says
    (``ecmascript``); ConditionError for one without a spelling.
    """
    return _to_js(expr, context,
                  state_names if state_names is not None else _DEFAULT_STATE_NAMES)


_DEFAULT_STATE_NAMES = {"time": "state.time", "steps": "state.steps"}


def _to_js(expr: Expr, context: ConditionContext | None, names: StateNames) -> str:
    if isinstance(expr, Literal):
        if isinstance(expr.value, bool):
            return "true" if expr.value else "false"
        if isinstance(expr.value, int):
            return str(expr.value)
        return repr(float(expr.value))
    if isinstance(expr, Name):
        if expr.parts[0] == "state" and len(expr.parts) == 2:
            spelling = names.get(expr.parts[1])
            if spelling is None:
                raise ConditionError(f"'{expr.dotted}' cannot be read here", expr.start,
                                     expr.end)
            return f"({spelling})"
        return expr.dotted
    if isinstance(expr, Unary):
        return f"({expr.op}{_to_js(expr.operand, context, names)})"
    if isinstance(expr, Binary):
        left, right = _to_js(expr.left, context, names), _to_js(expr.right, context, names)
        return f"({left} {expr.op} {right})"
    if isinstance(expr, Call):
        functions = context.functions if context is not None else BUILTIN_FUNCTIONS
        decl = functions.get(expr.func) or BUILTIN_FUNCTIONS.get(expr.func)
        if decl is None or not decl.ecmascript:
            raise ConditionError(
                f"function {expr.func!r} has no ECMAScript spelling: give it one in the "
                "platform profile (ecmascript = \"...\") to export this design to SCXML",
                expr.start, expr.end)
        args = ", ".join(_to_js(a, context, names) for a in expr.args)
        return f"{decl.ecmascript}({args})"
    raise TypeError(f"not a condition node: {expr!r}")


def _float_literal(value: float) -> str:
    text = repr(float(value))  # shortest text that round-trips, in Python and in C++
    return text if any(c in text for c in ".en") else text + ".0"


class _Printer:
    prec: dict[str, int]
    state_names: StateNames = {"time": "state.time", "steps": "state.steps"}

    def __init__(self, types: dict[int, str | None], context: ConditionContext) -> None:
        self.types = types
        self.ctx = context

    def type(self, node: Expr) -> str | None:
        return self.types.get(id(node))

    def emit(self, node: Expr) -> tuple[str, int]:
        """(source, binding strength of its outermost operator)."""
        if isinstance(node, Binary):
            return self.binary(node)
        if isinstance(node, Unary):
            return self.unary(node)
        if isinstance(node, Literal):
            return self.literal(node.value)
        if isinstance(node, Name):
            for part in node.parts:  # defence in depth: trees are built by the parser
                if part.startswith("_") or not part.isidentifier():
                    raise ConditionError(f"invalid name '{node.dotted}'", node.start, node.end)
            if node.is_robot:
                return node.dotted, _ATOM
            if node.parts[0] == "state" and len(node.parts) == 2:
                text = self.state_names.get(node.parts[1])
                if text is None:  # state.done/aborted where the back end was not told
                    raise ConditionError(f"'{node.dotted}' cannot be read here", node.start,
                                         node.end)
                return (text if text.replace(".", "").replace("_", "").isalnum()
                        else f"({text})"), _ATOM
            return self.constant(node)
        return self.call(node)

    def constant(self, node: Name) -> tuple[str, int]:
        const = self.ctx.constants.get(node.dotted)
        if const is None:
            return self.unknown_constant(node)
        return self.literal(const.value)

    def literal(self, value) -> tuple[str, int]:
        raise NotImplementedError

    def unary(self, node: Unary) -> tuple[str, int]:
        raise NotImplementedError

    def binary(self, node: Binary) -> tuple[str, int]:
        raise NotImplementedError

    def call(self, node: Call) -> tuple[str, int]:
        raise NotImplementedError

    def unknown_constant(self, node: Name) -> tuple[str, int]:
        raise NotImplementedError

    def operand(self, node: Expr, parent_prec: int, *, right: bool = False) -> str:
        text, prec = self.emit(node)
        if prec < parent_prec or (right and prec == parent_prec):
            return f"({text})"
        return text

    def args(self, node: Call) -> str:
        return ", ".join(self.emit(a)[0] for a in node.args)


class _Python(_Printer):
    prec = _PY_PREC

    def literal(self, value) -> tuple[str, int]:
        if isinstance(value, bool):
            return ("True" if value else "False"), _ATOM
        text = str(value) if isinstance(value, int) else _float_literal(value)
        return text, (_UNARY if text.startswith("-") else _ATOM)

    def unknown_constant(self, node: Name) -> tuple[str, int]:
        return f"_fsc_unknown({node.dotted!r})", _ATOM

    def unary(self, node: Unary) -> tuple[str, int]:
        if node.op == "!":
            return f"not {self.operand(node.operand, _PY_PREC['!'])}", _PY_PREC["!"]
        text = self.operand(node.operand, _UNARY)
        if text.startswith(("-", "+")):  # `-(-x)` reads better than `--x`
            text = f"({text})"
        return f"{node.op}{text}", _UNARY

    def binary(self, node: Binary) -> tuple[str, int]:
        op = node.op
        if op == "%":
            lt, rt = self.type(node.left), self.type(node.right)
            helper = ("_fsc_imod" if lt == rt == INT else
                      "_fsc_fmod" if FLOAT in (lt, rt) else "_fsc_mod")
            return f"{helper}({self.emit(node.left)[0]}, {self.emit(node.right)[0]})", _ATOM
        prec = _PY_PREC[op]
        if op in COMPARISON:
            # Python chains `a == b == c`; C means `(a == b) == c`: bracket nested comparisons.
            left = self.operand(node.left, prec + 1)
            right = self.operand(node.right, prec + 1)
        else:
            left = self.operand(node.left, prec)
            right = self.operand(node.right, prec, right=True)
        return f"{left} {_PY_OPS.get(op, op)} {right}", prec

    def call(self, node: Call) -> tuple[str, int]:
        decl = self.ctx.functions[node.func]
        callee = decl.python if decl.builtin else f"_fsc_fn_{node.func}"
        return f"{callee}({self.args(node)})", _ATOM


class _Cpp(_Printer):
    prec = _CPP_PREC

    def literal(self, value, *, wide: bool = False) -> tuple[str, int]:
        if isinstance(value, bool):
            return ("true" if value else "false"), _ATOM
        if isinstance(value, int):
            # An int literal in int arithmetic is made 64-bit, or `100000 * 100000` would
            # overflow C++'s 32-bit int.
            text = f"{value}LL" if wide else str(value)
        else:
            text = _float_literal(value)
        return text, (_UNARY if text.startswith("-") else _ATOM)

    def emit_wide(self, node: Expr) -> tuple[str, int]:
        if isinstance(node, Literal) and type(node.value) is int:
            return self.literal(node.value, wide=True)
        if isinstance(node, Name) and not node.is_robot:
            const = self.ctx.constants.get(node.dotted)
            if const is not None and type(const.value) is int:
                return self.literal(const.value, wide=True)
        return self.emit(node)

    def unknown_constant(self, node: Name) -> tuple[str, int]:
        raise ConditionError(f"'{node.dotted}' has no value: declare it as a design constant "
                             "or use a platform that defines it", node.start, node.end,
                             "unknown-constant")

    def wrapped(self, node: Expr, parent_prec: int, *, right: bool = False,
                wide: bool = False) -> str:
        text, prec = self.emit_wide(node) if wide else self.emit(node)
        if prec < parent_prec or (right and prec == parent_prec):
            return f"({text})"
        return text

    def unary(self, node: Unary) -> tuple[str, int]:
        wide = node.op == "-" and self.type(node) in (INT, DYNAMIC)
        text, prec = self.emit_wide(node.operand) if wide else self.emit(node.operand)
        # `- -x` must not print as `--x` (decrement), nor `!` apply to half a comparison.
        if prec < _ATOM and (prec < _UNARY or text.startswith(("-", "+"))):
            text = f"({text})"
        return f"{node.op}{text}", _UNARY

    def binary(self, node: Binary) -> tuple[str, int]:
        op = node.op
        prec = _CPP_PREC[op]
        lt, rt = self.type(node.left), self.type(node.right)
        wide = op in _INT_ARITHMETIC and lt in (INT, DYNAMIC) and rt in (INT, DYNAMIC)
        if op == "%" and FLOAT in (lt, rt):
            return f"std::fmod({self.emit(node.left)[0]}, {self.emit(node.right)[0]})", _ATOM
        if op in LOGICAL or op in COMPARISON:
            # g++ -Wparentheses (an error under -Werror) wants `a || (b && c)` and
            # `(a == b) == c` spelled out.
            left = self.bracketed(node.left, prec, op)
            right = self.bracketed(node.right, prec, op, right=True)
            return f"{left} {op} {right}", prec
        if op == "/":
            if lt == FLOAT:
                left = self.wrapped(node.left, prec)
            else:
                left = f"static_cast<double>({self.emit(node.left)[0]})"
            return f"{left} / {self.wrapped(node.right, prec, right=True)}", prec
        left = self.wrapped(node.left, prec, wide=wide)
        right = self.wrapped(node.right, prec, right=True, wide=wide)
        return f"{left} {op} {right}", prec

    def bracketed(self, node: Expr, prec: int, op: str, *, right: bool = False) -> str:
        text, child = self.emit(node)
        mixed_logic = isinstance(node, Binary) and node.op in LOGICAL and node.op != op
        nested_cmp = op in COMPARISON and (
            (isinstance(node, Binary) and node.op in COMPARISON)
            or (isinstance(node, Unary) and node.op == "!"))
        if child < prec or (right and child == prec) or mixed_logic or nested_cmp:
            return f"({text})"
        return text

    def call(self, node: Call) -> tuple[str, int]:
        decl = self.ctx.functions[node.func]
        callee = decl.cpp or decl.name
        if decl.cpp_common_type:
            # std::min(int64_t, double) does not deduce; name the common type.
            t = self.type(node)
            if t == FLOAT:
                callee += "<double>"
            elif t == INT:
                callee += "<std::int64_t>"
        return f"{callee}({self.args(node)})", _ATOM
