"""Check one condition: legacy form, raw target code, syntax, names and types.

:func:`analyse_condition` is what the checker runs for every transition and what the designer's
editor runs on every keystroke, so it stays cheap (one LALR parse and one walk of a small tree)
and never raises for bad input: every problem is a :class:`ConditionIssue` with offsets into the
text, 0-based, ``end`` exclusive.

Analyses are cached (:data:`ANALYSIS_CACHE`, a bounded LRU keyed by the text, ``lang`` and the
context's :attr:`~fsc.conditions.context.ConditionContext.fingerprint`): a design repeats the
same few conditions on many transitions, and the designer re-checks the whole design after
every edit, so most conditions are analysed once per session instead of once per transition
per check. The analysis is a function of those three alone, so a cached one is the same as a
fresh one.

Type rules (SPEC section 4): ``!``, ``&&``, ``||`` take bools; arithmetic and ``< <= > >=``
take numbers (int and float mix; ``/`` always gives float); ``==``/``!=`` compare two numbers or
two bools; the whole condition must be bool. A robot field of a platform-less design has a
*dynamic* type that fits everywhere.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field

from fsc.conditions.context import (
    BOOL,
    DYNAMIC,
    FLOAT,
    INT,
    STATE_NAMES,
    ConditionContext,
    type_of_value,
)
from fsc.conditions.errors import ConditionError, ConditionSyntaxError
from fsc.conditions.limits import MAX_LENGTH
from fsc.conditions.nodes import (
    ARITHMETIC,
    COMPARISON,
    EQUALITY,
    LOGICAL,
    Binary,
    Call,
    Expr,
    Literal,
    Name,
    Unary,
)
from fsc.conditions.parser import parse_condition, too_long
from fsc.diagnostics import Severity
from fsc.lru import LruCache
from fsc.reserved import ROBOT_ATTRIBUTES
from fsc.suggest import did_you_mean

# The paper's Figure 3 writes conditions as C++ statements: `if (EXPR) return true;`.
LEGACY = re.compile(r"\A\s*if\s*\((?P<expr>.*)\)\s*return\s+true\s*;?\s*\Z", re.DOTALL)
_LOOKS_LIKE_CODE = re.compile(r";|\breturn\b|::|->|\bif\b")


@dataclass(frozen=True)
class ConditionIssue:
    severity: Severity
    message: str
    start: int
    end: int
    code: str = ""

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR


@dataclass
class ConditionAnalysis:
    text: str
    kind: str
    """``"empty"`` (always true), ``"expr"`` (a condition of the language) or ``"raw"``."""
    expr: Expr | None = None
    """The tree; None for empty and raw conditions and when the text does not parse."""
    type: str | None = None
    """``bool``, ``int``, ``float``, ``dynamic``, or None when it could not be typed."""
    issues: list[ConditionIssue] = field(default_factory=list)
    legacy: bool = False
    """True when the text was the legacy form ``if (EXPR) return true;``."""
    expr_text: str = ""
    """The condition proper: ``EXPR`` of the legacy form, the stripped text otherwise."""

    @property
    def ok(self) -> bool:
        """No errors: translators and the evaluator may use ``expr``."""
        return not any(i.is_error for i in self.issues)

    @property
    def errors(self) -> list[ConditionIssue]:
        return [i for i in self.issues if i.is_error]


AnalysisCache = LruCache[ConditionAnalysis]
"""A thread-safe LRU of condition analyses. Entries are shared: whoever reads one through
:func:`cached_analysis` must not change it (:func:`analyse_condition` hands out a copy)."""

ANALYSIS_CACHE = AnalysisCache(8_192)
"""The analyses of the conditions analysed last. Sized for big designs (the 10,000-state
design of bench/load.py has 1,855 distinct conditions) and bounded in memory: an entry takes
about 2.6 kB for a condition of 75 characters, so at most about 20 MB."""

# Context fingerprint -> a small int that stands for it in cache keys (cheap to hash and to
# compare, where the fingerprint is a tuple of every field, constant and function). Serials
# are never reused, so forgetting the table (when it grows) only costs cache misses.
_serials: dict[tuple, int] = {}
_next_serial = itertools.count()
_SERIALS_KEPT = 256


def _serial(context: ConditionContext) -> int:
    """The context's serial; -1 when it cannot be cached (a hand-built context holding
    something unhashable, such as a function declared with a list of parameters)."""
    serial = context.__dict__.get("_fsc_analysis_serial")
    if serial is None:
        fingerprint = context.fingerprint
        try:
            serial = _serials.get(fingerprint)
        except TypeError:
            serial = -1
        if serial is None:
            if len(_serials) >= _SERIALS_KEPT:
                _serials.clear()
            serial = _serials[fingerprint] = next(_next_serial)
        context.__dict__["_fsc_analysis_serial"] = serial
    return serial


def cached_analysis(text: str, *, lang: str | None = None,
                    context: ConditionContext | None = None) -> ConditionAnalysis:
    """:func:`analyse_condition` without the copy: the analysis is shared with the cache and
    with every other caller, so it must be read only (the checker reads thousands)."""
    if context is None:
        context = _NO_PLATFORM
    serial = _serial(context)
    if serial < 0:
        return _analyse(text, lang, context)
    key = (text, lang, serial)
    found = ANALYSIS_CACHE.get(key)
    if found is None:
        found = _analyse(text, lang, context)
        ANALYSIS_CACHE.put(key, found)
    return found


def analyse_condition(text: str, *, lang: str | None = None,
                      context: ConditionContext | None = None) -> ConditionAnalysis:
    """Everything there is to say about one condition, in ``context`` (None: no platform).

    The result is the caller's own (a copy of the cached analysis: its ``issues`` list may be
    changed freely)."""
    a = cached_analysis(text, lang=lang, context=context)
    return ConditionAnalysis(a.text, a.kind, a.expr, a.type, list(a.issues), a.legacy,
                             a.expr_text)


def _analyse(text: str, lang: str | None, context: ConditionContext) -> ConditionAnalysis:
    if lang:
        return _analyse_raw(text, lang, context)
    if not text.strip():
        return ConditionAnalysis(text, "empty", type=BOOL)
    issues: list[ConditionIssue] = []
    source, legacy = text, False
    match = LEGACY.match(text)
    if match:
        # Blank out the wrapper instead of cutting it off: offsets stay those of `text`.
        s, e = match.span("expr")
        source = " " * s + text[s:e] + " " * (len(text) - e)
        legacy = True
        inner = text[s:e].strip()
        issues.append(ConditionIssue(
            Severity.NOTE, f"legacy C++ form 'if (...) return true;' read as the condition "
            f"'{_squash(inner)}'", 0, len(text), "legacy-condition"))
    analysis = ConditionAnalysis(text, "expr", issues=issues, legacy=legacy,
                                 expr_text=source.strip())
    try:
        expr = parse_condition(source)
    except ConditionSyntaxError as exc:
        message = exc.message
        if exc.code == "condition-syntax" and _LOOKS_LIKE_CODE.search(text):
            message += " (to keep raw C++ code, mark the transition lang=\"cpp\")"
        issues.append(ConditionIssue(Severity.ERROR, message, exc.start, exc.end, exc.code))
        return analysis
    if expr is None:  # `if () return true;`
        issues.append(ConditionIssue(Severity.ERROR, "empty condition inside 'if ( )'",
                                     0, len(text), "condition-syntax"))
        return analysis
    try:
        analysis.type = check_expr(expr, context, issues)
    except RecursionError:  # a hostile file: thousands of nested operators
        issues.append(_too_deep(text))
        return analysis
    analysis.expr = expr
    issues.sort(key=lambda i: i.start)  # stable: the legacy note stays first
    return analysis


def analyse_expression(text: str, *, context: ConditionContext | None = None,
                       expected: str | None = None, what: str = "the parameter"
                       ) -> ConditionAnalysis:
    """An expression of the condition language that is not a condition: an action parameter
    (SPEC section 8.2). Any type goes unless ``expected`` says (an int is accepted for a
    float); ``what`` names it in the message. Empty text is an error."""
    context = context or _NO_PLATFORM
    issues: list[ConditionIssue] = []
    analysis = ConditionAnalysis(text, "expr", issues=issues, expr_text=text.strip())
    try:
        expr = parse_condition(text)
    except ConditionSyntaxError as exc:
        issues.append(ConditionIssue(Severity.ERROR, exc.message, exc.start, exc.end,
                                     exc.code))
        return analysis
    if expr is None:
        issues.append(ConditionIssue(Severity.ERROR, f"{what} has no value: write an "
                                     "expression", 0, len(text), "empty-expression"))
        return analysis
    try:
        t = _TypeChecker(context, issues).type_of(expr)
    except RecursionError:
        issues.append(_too_deep(text))
        return analysis
    if t is not None and expected is not None and t != DYNAMIC and t != expected \
            and not (expected == FLOAT and t == INT):
        issues.append(ConditionIssue(Severity.ERROR, f"{what} is {expected}, but this is {t}",
                                     expr.start, expr.end, "param-type"))
    analysis.type, analysis.expr = t, expr
    issues.sort(key=lambda i: i.start)
    return analysis


def check_condition(text: str, context: ConditionContext | None = None, *,
                    lang: str | None = None) -> list[ConditionIssue]:
    """The editor's per-keystroke call: the issues of one condition string."""
    return analyse_condition(text, lang=lang, context=context).issues


def _analyse_raw(text: str, lang: str, context: ConditionContext) -> ConditionAnalysis:
    if len(text) > MAX_LENGTH:
        error = too_long(text)
        return ConditionAnalysis(text, "raw", issues=[ConditionIssue(
            Severity.ERROR, error.message, error.start, error.end, error.code)])
    issues = [ConditionIssue(
        Severity.WARNING,
        f"raw {lang} code: passed verbatim to the {lang} generator and not checked; the other "
        "back ends (Python engine, SCXML) cannot run this transition", 0, len(text),
        "raw-condition")]
    portable = cached_analysis(text, context=context)
    if portable.kind == "expr" and portable.ok and portable.type in (BOOL, DYNAMIC):
        issues.append(ConditionIssue(
            Severity.NOTE, f"this is also a valid portable condition: remove lang=\"{lang}\" to "
            "run it on every back end", 0, len(text), "raw-condition-portable"))
    return ConditionAnalysis(text, "raw", issues=issues, expr_text=text.strip())


def _too_deep(text: str | None, start: int = 0, end: int | None = None) -> ConditionIssue:
    return ConditionIssue(Severity.ERROR, "the condition is nested too deeply to check",
                          start, len(text or "") if end is None else end, "too-deep")


def _squash(text: str) -> str:
    return " ".join(text.split())


def _numeric(t: str | None) -> bool:
    return t in (INT, FLOAT, DYNAMIC)


def _boolish(t: str | None) -> bool:
    return t in (BOOL, DYNAMIC)


def check_expr(expr: Expr, context: ConditionContext, issues: list[ConditionIssue],
               types: dict[int, str | None] | None = None) -> str | None:
    """Type-check a parsed condition; appends to ``issues``; returns the condition's type."""
    t = _TypeChecker(context, issues, types).type_of(expr)
    if t is not None and t not in (BOOL, DYNAMIC):
        issues.append(ConditionIssue(
            Severity.ERROR, f"a condition must be bool, but this is {t} (compare it, e.g. "
            "'... > 0')", expr.start, expr.end, "not-bool"))
    return t


def infer_types(expr: Expr, context: ConditionContext, *, condition: bool = True
                ) -> dict[int, str | None]:
    """id(node) -> type for every node of ``expr``; raises ConditionError on the first error
    (translators use this: nothing unchecked is ever translated). ``condition=False``: an
    expression of any type (an action parameter)."""
    issues: list[ConditionIssue] = []
    types: dict[int, str | None] = {}
    try:
        if condition:
            check_expr(expr, context, issues, types)
        else:
            _TypeChecker(context, issues, types).type_of(expr)
    except RecursionError:
        issues.append(_too_deep(None, expr.start, expr.end))
    for issue in issues:
        if issue.is_error:
            raise ConditionError(issue.message, issue.start, issue.end, issue.code)
    return types


class _TypeChecker:
    """Types each node; a node that has an error types as None, so errors do not cascade."""

    def __init__(self, context: ConditionContext, issues: list[ConditionIssue],
                 types: dict[int, str | None] | None = None) -> None:
        self.ctx = context
        self.issues = issues
        self.types = types
        """When given, id(node) -> type of every node (the translators need them)."""

    def error(self, node, message: str, code: str, start: int | None = None,
              end: int | None = None) -> None:
        self.issues.append(ConditionIssue(Severity.ERROR, message,
                                          node.start if start is None else start,
                                          node.end if end is None else end, code))

    def warn(self, node, message: str, code: str) -> None:
        self.issues.append(ConditionIssue(Severity.WARNING, message, node.start, node.end, code))

    def type_of(self, node: Expr) -> str | None:
        if isinstance(node, Binary):
            t = self.binary(node)
        elif isinstance(node, Name):
            t = self.name(node)
        elif isinstance(node, Literal):
            t = type_of_value(node.value)
        elif isinstance(node, Unary):
            t = self.unary(node)
        else:
            t = self.call(node)
        if self.types is not None:
            self.types[id(node)] = t
        return t

    # ---- names -------------------------------------------------------------------------

    def name(self, node: Name) -> str | None:
        ctx = self.ctx
        if node.is_robot:
            if len(node.parts) == 1:
                example = next(iter(sorted(ctx.fields or ())), "ballknown")
                self.error(node, f"'robot' is the robot itself: name one of its fields, e.g. "
                           f"'robot.{example}'", "unknown-name")
                return None
            if node.parts[1] in ROBOT_ATTRIBUTES:
                self.error(node, f"'{node.dotted}' cannot be a robot field: the robot object "
                           f"uses the name '{node.parts[1]}' itself", "reserved-name")
                return None
            t = ctx.field_type(node.field)
            if t is not None:
                return t
            group = ctx.field_groups.get(node.field)
            if group:
                listed = ", ".join(f"robot.{g}" for g in sorted(group)[:4])
                self.error(node, f"'{node.dotted}' is a group of fields, not a value: use "
                           f"{listed}", "unknown-name")
            else:
                hint = did_you_mean(node.field, ctx.fields or (), lambda c: f"robot.{c}")
                self.error(node, f"unknown robot field '{node.dotted}' on "
                           f"{_platform(ctx)}{hint}", "unknown-name")
            return None
        if node.parts[0] == "state" and len(node.parts) > 1:
            t = STATE_NAMES.get(node.parts[1]) if len(node.parts) == 2 else None
            if t is None:
                self.error(node, f"unknown name '{node.dotted}': a state offers state.time "
                           "(seconds since it was entered) and state.steps", "unknown-name")
            return t
        if len(node.parts) == 1:
            name = node.parts[0]
            const = ctx.constants.get(name)
            if const is not None:
                return const.type
            if name in ctx.functions:
                self.error(node, f"'{name}' is a function: call it, e.g. "
                           f"'{ctx.functions[name].signature}'", "type-mismatch")
                return None
        if ctx.fields is not None and node.dotted in ctx.fields:
            self.error(node, f"unknown name '{node.dotted}': robot fields are written "
                       f"'robot.{node.dotted}'", "unknown-name")
            return None
        if ctx.dynamic and len(node.parts) == 1:
            # SPEC section 5: without a platform, syntax only. Run, it fails clearly
            # (runtime._fsc_unknown) unless the design declares it.
            return DYNAMIC
        names = list(ctx.constants) + [f"robot.{f}" for f in ctx.fields or ()]
        self.error(node, f"unknown name '{node.dotted}'{did_you_mean(node.dotted, names)}",
                   "unknown-name")
        return None

    # ---- operators ---------------------------------------------------------------------

    def unary(self, node: Unary) -> str | None:
        t = self.type_of(node.operand)
        if t is None:
            return None
        if node.op == "!":
            if not _boolish(t):
                self.error(node, f"'{node.spelling}' needs a bool, but its operand is {t}",
                           "type-mismatch")
                return None
            return BOOL
        if not _numeric(t):
            self.error(node, f"unary '{node.op}' needs a number, but its operand is {t}",
                       "type-mismatch")
            return None
        return t

    def binary(self, node: Binary) -> str | None:
        left, right = node.left, node.right
        lt, rt = self.type_of(left), self.type_of(right)
        op, spelled = node.op, node.spelling or node.op
        if op in COMPARISON | ARITHMETIC:
            if isinstance(left, Unary) and left.spelling == "not" and not left.parens:
                self.warn(node, f"'not' binds tighter than '{spelled}' here, as '!' does in C: "
                          f"this reads (not ...) {spelled} ...; add parentheses",
                          "not-precedence")
        if op in COMPARISON and isinstance(left, Binary) and left.op in COMPARISON \
                and not left.parens:
            self.warn(node, f"this reads (... {left.spelling} ...) {spelled} ... as in C, not "
                      "as a chained comparison in Python; add parentheses", "chained-comparison")
        if op in COMPARISON and left == right and not isinstance(left, Literal):
            what = f"'{left.dotted}'" if isinstance(left, Name) else "an expression"
            self.warn(node, f"compares {what} with itself: the result never changes",
                      "self-comparison")
        if lt is None or rt is None:
            return None
        if op in LOGICAL:
            for side, t in ((left, lt), (right, rt)):
                if not _boolish(t):
                    self.error(side, f"'{spelled}' needs bool operands, but this is {t}",
                               "type-mismatch")
            return BOOL if _boolish(lt) and _boolish(rt) else None
        if op in EQUALITY:
            if (_numeric(lt) and _numeric(rt)) or (_boolish(lt) and _boolish(rt)):
                return BOOL
            self.error(node, f"cannot compare {lt} with {rt} using '{spelled}'",
                       "type-mismatch")
            return None
        bad = [(side, t) for side, t in ((left, lt), (right, rt)) if not _numeric(t)]
        if len(bad) == 2:
            self.error(node, f"'{spelled}' needs numbers, but both operands are "
                       f"{lt if lt == rt else f'{lt} and {rt}'}", "type-mismatch")
            return None
        if bad:
            side, t = bad[0]
            self.error(side, f"'{spelled}' needs numbers, but this is {t}", "type-mismatch")
            return None
        if op in COMPARISON:
            return BOOL
        if op == "/":
            return FLOAT
        return _promote(lt, rt)

    # ---- calls -------------------------------------------------------------------------

    def call(self, node: Call) -> str | None:
        ctx = self.ctx
        arg_types = [self.type_of(a) for a in node.args]
        decl = ctx.functions.get(node.func)
        if decl is None:
            if node.func in ctx.constants:
                message = f"'{node.func}' is a constant, not a function"
            else:
                message = (f"unknown function '{node.func}'"
                           f"{did_you_mean(node.func, ctx.functions)}")
            self.error(node, message, "unknown-function", end=node.name_end)
            return None
        if len(node.args) != len(decl.params):
            n = len(decl.params)
            self.error(node, f"{node.func}() takes {n} argument{'s' if n != 1 else ''}, "
                       f"got {len(node.args)} ({decl.signature})", "arity")
            return None
        ok = True
        for i, (arg, t, param) in enumerate(zip(node.args, arg_types, decl.params, strict=True)):
            if t is None:
                ok = False
            elif not _fits(t, param):
                self.error(arg, f"argument {i + 1} of {node.func}() must be {param}, but this "
                           f"is {t}", "type-mismatch")
                ok = False
        if not ok:
            return None
        if decl.returns == "number":
            numbers = [t for t, p in zip(arg_types, decl.params, strict=True)
                       if p == "number" and t is not None]  # ok: no argument type is None
            return _promote(*numbers) if numbers else INT
        return decl.returns


def _platform(ctx: ConditionContext) -> str:
    return f"platform '{ctx.profile_name}'" if ctx.profile_name else "this platform"


def _fits(t: str, param: str) -> bool:
    if t == DYNAMIC:
        return True
    if param in ("number", FLOAT):
        return t in (INT, FLOAT)
    return t == param


def _promote(*types: str) -> str:
    if FLOAT in types:
        return FLOAT
    if DYNAMIC in types:
        return DYNAMIC
    return INT


_NO_PLATFORM = ConditionContext()
