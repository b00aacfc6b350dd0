"""Conditions as solver terms: the condition language (SPEC sections 4 and 8) in z3.

A :class:`Translator` turns a checked condition tree into a z3 Boolean term, together with the
term that says when evaluating it raises no error (a division or modulo by zero; ``&&`` and
``||`` short-circuit, so ``x != 0 && 1 / x > 2`` is always defined). The mapping:

- ``bool`` fields and literals are z3 Booleans, ``int`` ones z3 integers bounded to 64 bits,
  ``float`` ones z3 **reals** (exact arithmetic: no rounding, no infinities, no NaN). A claim
  about a guard is a claim about its real-number reading; the witnesses are checked again with
  the reference evaluator (:func:`fsc.conditions.evaluate`) before they are shown.
- A robot field of a design without a platform takes its sort from how it is used (a bool
  where a bool is expected, a real elsewhere); a field used both ways makes the condition
  opaque.
- constants are their values; a built-in function is its row's ``solver`` reading
  (:data:`fsc.conditions.functions.BUILTIN_FUNCTIONS`: ``If`` terms for abs/min/max); any other
  platform function is an uninterpreted function of its declared signature (the solver knows
  only that equal arguments give equal results).
- ``/`` is real division; ``%`` is C's (truncating, the sign of the dividend) on ints and
  ``fmod`` on floats.
- ``state.time`` (a real) and ``state.steps`` (an integer) are at least 0; each state of the
  active chain has its own (an ancestor's transition reads the ancestor's time, which is at
  least that of the states inside it).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import z3
from z3.z3 import _to_expr_ref

from fsc.conditions.context import BOOL, DYNAMIC, FLOAT, INT, ConditionContext
from fsc.conditions.nodes import ARITHMETIC, LOGICAL, Binary, Call, Expr, Literal, Name, Unary

INT64_MIN, INT64_MAX = -(2**63), 2**63 - 1
STATE_TIME, STATE_STEPS = "state.time", "state.steps"
NUMBER = "number"


class Opaque(Exception):
    """A condition the translator cannot read faithfully: the analysis must not guess."""


@dataclass
class Term:
    """A translated condition: its value and when it evaluates without an error."""

    value: z3.BoolRef
    defined: z3.BoolRef | None
    """None: always defined (no division or modulo that could be by zero)."""
    inputs: dict[str, z3.ExprRef] = field(default_factory=dict)
    """Name shown in a witness (``robot.ball.distance``, ``state.time``) -> its variable."""
    calls: dict[str, z3.ExprRef] = field(default_factory=dict)
    """Source text of a platform function call -> its (uninterpreted) application."""
    variables: dict[str, tuple[str, str, z3.ExprRef]] = field(default_factory=dict)
    """Variable key -> (name shown, kind, variable): what a translator reusing the term must
    know of its inputs (their bounds)."""


_TERMS: dict[tuple, Term] = {}
"""Translated conditions of typed designs by (context fingerprint, text, scope): a guard of a
composite state is in the chain of every state inside it, and after an edit only the edited
text is new. z3 terms are immutable and shared by name, so any translator may reuse them."""
_TERMS_KEPT = 65_536


def _sort(kind: str) -> z3.SortRef:
    return z3.BoolSort() if kind == BOOL else z3.IntSort() if kind == INT else z3.RealSort()


def real_value(value: float | int) -> z3.ArithRef:
    """A number as the exact decimal it is written as (``0.1`` is 1/10, not a binary
    fraction): floats are read as reals."""
    fraction = Fraction(repr(value)) if isinstance(value, float) else Fraction(value)
    return z3.RealVal(f"{fraction.numerator}/{fraction.denominator}")


class Translator:
    """Translates the conditions of one active chain: shares variables between them.

    ``scopes``: which state's ``state.time`` a condition reads is given per call; the chain's
    time variables are ordered by :meth:`time_order` (outer states were entered no later)."""

    def __init__(self, context: ConditionContext,
                 ranges: dict[str, tuple[float | None, float | None]] | None = None) -> None:
        self.ctx = context
        self.ranges = ranges or {}
        self.variables: dict[str, tuple[str, z3.ExprRef]] = {}
        """Variable key -> (kind, variable)."""
        self.bounds: list[z3.BoolRef] = []
        """What is known of the inputs whatever the guards: int ranges, profile ranges, time."""
        self._functions: dict[tuple, z3.FuncDeclRef] = {}
        self._scope = ""
        self._text = ""
        self._term: Term | None = None

    # ---- public ----------------------------------------------------------------------------

    def translate(self, expr: Expr | None, text: str = "", scope: str = "") -> Term:
        """``expr`` (None: an empty condition, always true) read in state ``scope``.

        Raises :class:`Opaque` when the condition cannot be translated faithfully."""
        term = Term(z3.BoolVal(True), None)
        if expr is None:
            return term
        # a platform-less field's sort depends on the chain's other guards: not reused then
        key = None if self.ctx.dynamic or not text else (self.ctx.fingerprint, text, scope)
        cached = _TERMS.get(key) if key is not None else None
        if cached is not None:
            self._term = None
            for name, (shown, kind, _) in cached.variables.items():
                self._variable(name, shown, kind)
            return cached
        self._scope, self._text, self._term = scope, text, term
        try:
            value, kind, defined = self._node(expr, BOOL)
        except RecursionError:
            raise Opaque("the condition is nested too deeply") from None
        if kind != BOOL:
            raise Opaque("the condition is not bool")
        term.value, term.defined = value, defined
        if key is not None:
            if len(_TERMS) >= _TERMS_KEPT:
                _TERMS.clear()
            _TERMS[key] = term
        return term

    def time_order(self, inner: str, outer: str) -> None:
        """State ``outer`` contains ``inner``: it was entered no later than ``inner``."""
        for name in (STATE_TIME, STATE_STEPS):
            a = self.variables.get(self._state_key(name, inner))
            b = self.variables.get(self._state_key(name, outer))
            if a is not None and b is not None:
                self.bounds.append(b[1] >= a[1])

    # ---- nodes -----------------------------------------------------------------------------

    def _node(self, node: Expr, want: str) -> tuple[z3.ExprRef, str, z3.BoolRef | None]:
        """(term, kind, defined) of ``node``; ``want`` is the kind the parent expects (BOOL,
        NUMBER or DYNAMIC), which fixes the sort of a platform-less robot field."""
        if isinstance(node, Literal):
            v = node.value
            if isinstance(v, bool):
                return z3.BoolVal(v), BOOL, None
            if isinstance(v, int):
                return z3.IntVal(v), INT, None
            return real_value(v), FLOAT, None
        if isinstance(node, Name):
            term, kind = self._name(node, want)
            return term, kind, None
        if isinstance(node, Unary):
            if node.op == "!":
                term, kind, defined = self._node(node.operand, BOOL)
                _expect(kind, BOOL)
                return negation(term), BOOL, defined
            term, kind, defined = self._node(node.operand, NUMBER)
            _expect(kind, NUMBER)
            return (-term if node.op == "-" else term), kind, defined
        if isinstance(node, Binary):
            return self._binary(node)
        return self._call(node)

    def _binary(self, node: Binary) -> tuple[z3.ExprRef, str, z3.BoolRef | None]:
        op = node.op
        if op in LOGICAL:
            a, ka, da = self._node(node.left, BOOL)
            b, kb, db = self._node(node.right, BOOL)
            _expect(ka, BOOL)
            _expect(kb, BOOL)
            if op == "&&":  # the right side is evaluated only when the left is true
                return conj(a, b), BOOL, _and(da, None if db is None else disj(negation(a), db))
            return disj(a, b), BOOL, _and(da, None if db is None else disj(a, db))
        if op in ("==", "!="):
            # the side that knows its kind tells a platform-less field on the other side
            left_kind = _static_kind(node.left, self.ctx)
            right_kind = _static_kind(node.right, self.ctx)
            want_left = right_kind if right_kind != DYNAMIC else NUMBER
            a, ka, da = self._node(node.left, BOOL if want_left == BOOL else NUMBER)
            want_right = BOOL if ka == BOOL or left_kind == BOOL else NUMBER
            b, kb, db = self._node(node.right, want_right)
            if (ka == BOOL) != (kb == BOOL):
                raise Opaque("a bool compared with a number")
            if ka != BOOL:
                a, b = _promote(a, ka, b, kb)
            test = a == b if op == "==" else a != b
            return test, BOOL, _and(da, db)
        a, ka, da = self._node(node.left, NUMBER)
        b, kb, db = self._node(node.right, NUMBER)
        _expect(ka, NUMBER)
        _expect(kb, NUMBER)
        defined = _and(da, db)
        if op in ARITHMETIC:
            if op == "/":
                ra, rb = to_real(a) if ka == INT else a, to_real(b) if kb == INT else b
                return ra / rb, FLOAT, _and(defined, rb != 0)
            kind = INT if ka == INT and kb == INT else FLOAT
            a, b = _promote(a, ka, b, kb)
            if op == "%":
                return _c_mod(a, b, kind), kind, _and(defined, b != 0)
            result = a + b if op == "+" else a - b if op == "-" else a * b
            return result, kind, defined
        a, b = _promote(a, ka, b, kb)
        test = {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[op]
        return test, BOOL, defined

    def _call(self, node: Call) -> tuple[z3.ExprRef, str, z3.BoolRef | None]:
        decl = self.ctx.functions.get(node.func)
        if decl is None:
            raise Opaque(f"unknown function {node.func!r}")
        if len(decl.params) != len(node.args):
            raise Opaque(f"{node.func}() with the wrong number of arguments")
        args: list[z3.ExprRef] = []
        kinds: list[str] = []
        defined: list[z3.BoolRef | None] = []
        for arg, param in zip(node.args, decl.params, strict=True):
            term, kind, d = self._node(arg, BOOL if param == BOOL else NUMBER)
            if param == BOOL:
                _expect(kind, BOOL)
            else:
                _expect(kind, NUMBER)
                if param == FLOAT and kind == INT:
                    term, kind = to_real(term), FLOAT
                elif param == INT and kind != INT:
                    raise Opaque(f"argument of {node.func}() is not an int")
            args.append(term)
            kinds.append(kind)
            defined.append(d)
        numbers = [k for k, p in zip(kinds, decl.params, strict=True) if p == NUMBER]
        returns = decl.returns
        if returns == NUMBER:
            returns = FLOAT if FLOAT in numbers else INT
        if decl.builtin and decl.solver is not None:
            if FLOAT in numbers:  # a float among the arguments makes them all float
                args = [to_real(a) if k == INT else a for a, k in zip(args, kinds, strict=True)]
            return decl.solver(ite, *args), returns, _and(*defined)
        key = (decl.name, tuple(kinds), returns)
        function = self._functions.get(key)
        if function is None:
            # named by its signature: the same function in every chain and cached term
            function = z3.Function(f"{decl.name}({','.join(kinds)})->{returns}",
                                   *(_sort(k) for k in kinds), _sort(returns))
            self._functions[key] = function
        application = function(*args)
        if self._term is not None:
            self._term.calls[self._text[node.start:node.end] or node.func] = application
        return application, returns, _and(*defined)

    # ---- names -----------------------------------------------------------------------------

    def _name(self, node: Name, want: str) -> tuple[z3.ExprRef, str]:
        if node.is_robot:
            declared = self.ctx.field_type(node.field)
            if declared is None:
                raise Opaque(f"unknown field {node.dotted!r}")
            kind = declared
            if declared == DYNAMIC:
                known = self.variables.get(node.dotted)
                kind = known[0] if known else (BOOL if want == BOOL else FLOAT)
            return self._variable(node.dotted, node.dotted, kind), kind
        if node.dotted in (STATE_TIME, STATE_STEPS):
            kind = FLOAT if node.dotted == STATE_TIME else INT
            key = self._state_key(node.dotted, self._scope)
            outer = self._scope not in ("", "0")  # an ancestor's time: named apart
            return self._variable(key, key if outer else node.dotted, kind), kind
        constant = self.ctx.constants.get(node.dotted)
        if constant is None:
            raise Opaque(f"{node.dotted!r} has no value")
        value = constant.value
        if isinstance(value, bool):
            return z3.BoolVal(value), BOOL
        if constant.type == FLOAT or isinstance(value, float):
            return real_value(value), FLOAT
        return z3.IntVal(value), INT

    @staticmethod
    def _state_key(name: str, scope: str) -> str:
        return f"{name}@{scope}"

    def _variable(self, key: str, shown: str, kind: str) -> z3.ExprRef:
        known = self.variables.get(key)
        if known is not None:
            if known[0] != kind:
                raise Opaque(f"{shown!r} is used both as {known[0]} and as {kind}")
            variable = known[1]
        else:
            variable = z3.Const(key, _sort(kind))
            self.variables[key] = (kind, variable)
            if kind == INT:
                self.bounds.append(conj(variable >= INT64_MIN, variable <= INT64_MAX))
            if key.startswith("state."):
                self.bounds.append(variable >= 0)  # time and steps since the state's entry
            low, high = self.ranges.get(shown.removeprefix("robot."), (None, None))
            if kind != BOOL:
                if low is not None:
                    self.bounds.append(variable >= _number(low, kind))
                if high is not None:
                    self.bounds.append(variable <= _number(high, kind))
        if self._term is not None:
            self._term.inputs[shown] = variable
            self._term.variables[key] = (shown, kind, variable)
        return variable


# ---- helpers ---------------------------------------------------------------------------------


def _number(value: float | int, kind: str) -> z3.ArithRef:
    return z3.IntVal(int(value)) if kind == INT and float(value).is_integer() else \
        real_value(value)


def _expect(kind: str, want: str) -> None:
    if want == BOOL and kind != BOOL:
        raise Opaque("a number where a bool is expected")
    if want == NUMBER and kind == BOOL:
        raise Opaque("a bool where a number is expected")


def _static_kind(node: Expr, ctx: ConditionContext) -> str:
    """The kind of ``node`` as far as it is known without translating it (DYNAMIC: not
    known, a platform-less field or an expression of them)."""
    if isinstance(node, Literal):
        return BOOL if isinstance(node.value, bool) else NUMBER
    if isinstance(node, Name):
        if node.is_robot:
            t = ctx.field_type(node.field)
            return BOOL if t == BOOL else DYNAMIC if t in (None, DYNAMIC) else NUMBER
        constant = ctx.constants.get(node.dotted)
        if constant is not None:
            return BOOL if constant.type == BOOL else NUMBER
        return NUMBER  # state.time, state.steps
    if isinstance(node, Unary):
        return BOOL if node.op == "!" else NUMBER
    if isinstance(node, Binary):
        return NUMBER if node.op in ARITHMETIC else BOOL
    decl = ctx.functions.get(node.func)
    return BOOL if decl is not None and decl.returns == BOOL else NUMBER


def _promote(a: z3.ExprRef, ka: str, b: z3.ExprRef, kb: str) -> tuple[z3.ExprRef, z3.ExprRef]:
    """Int with float compares (and computes) as reals."""
    if ka == INT and kb != INT:
        return to_real(a), b
    if kb == INT and ka != INT:
        return a, to_real(b)
    return a, b


def _c_mod(a: z3.ArithRef, b: z3.ArithRef, kind: str) -> z3.ArithRef:
    """``a % b`` as C computes it: ``a - b * trunc(a / b)`` (``fmod`` for floats)."""
    if kind == INT:
        quotient = ite(a >= 0, a / b, -((-a) / b))  # z3's int division is Euclidean
        return a - b * quotient
    ratio = a / b
    truncated = ite(ratio >= 0, to_real(z3.ToInt(ratio)), -to_real(z3.ToInt(-ratio)))
    return a - b * truncated


def _and(*terms: z3.BoolRef | None) -> z3.BoolRef | None:
    """The conjunction of the definedness conditions given (None: always defined)."""
    needed = [t for t in terms if t is not None]
    if not needed:
        return None
    return needed[0] if len(needed) == 1 else conj(*needed)


# ---- term constructors -----------------------------------------------------------------------
# z3's own And/Or/Not/If/ToReal check and coerce their arguments in Python (about 0.1 ms a
# call); the terms here are always z3 terms of the right sorts, so they go to the C API
# directly (about 0.015 ms).


def conj(*terms: z3.BoolRef) -> z3.BoolRef:
    ctx = terms[0].ctx
    array = (z3.Ast * len(terms))(*(t.as_ast() for t in terms))
    return z3.BoolRef(z3.Z3_mk_and(ctx.ref(), len(terms), array), ctx)


def disj(*terms: z3.BoolRef) -> z3.BoolRef:
    ctx = terms[0].ctx
    array = (z3.Ast * len(terms))(*(t.as_ast() for t in terms))
    return z3.BoolRef(z3.Z3_mk_or(ctx.ref(), len(terms), array), ctx)


def implies(premise: z3.BoolRef, conclusion: z3.BoolRef) -> z3.BoolRef:
    ctx = premise.ctx
    return z3.BoolRef(z3.Z3_mk_implies(ctx.ref(), premise.as_ast(), conclusion.as_ast()), ctx)


def negation(term: z3.BoolRef) -> z3.BoolRef:
    return z3.BoolRef(z3.Z3_mk_not(term.ctx.ref(), term.as_ast()), term.ctx)


def ite(condition: z3.BoolRef, then: z3.ExprRef, otherwise: z3.ExprRef) -> z3.ExprRef:
    ctx = condition.ctx
    return _to_expr_ref(z3.Z3_mk_ite(ctx.ref(), condition.as_ast(), then.as_ast(),
                                        otherwise.as_ast()), ctx)


def to_real(term: z3.ArithRef) -> z3.ArithRef:
    return z3.ArithRef(z3.Z3_mk_int2real(term.ctx.ref(), term.as_ast()), term.ctx)


