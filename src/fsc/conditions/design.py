"""The condition, action and constant rules of :mod:`fsc.checker` for a whole design.

=============================  =======  ======================================================
code                           level    what
=============================  =======  ======================================================
``condition-syntax``           error    a condition that does not parse
``underscore-name``            error    a name beginning with ``_`` (``robot.__class__``)
``literal-range``              error    a number too large (ints are 64-bit)
``unknown-name``               error    a robot field or constant the platform does not declare
``unknown-function``           error    a call of a function nobody declares
``arity``                      error    a call with the wrong number of arguments
``type-mismatch``              error    an operand or argument of the wrong type
``not-bool``                   error    a condition whose value is not bool
``too-deep``                   error    thousands of nested operators (a hostile file)
``not-precedence``             warning  ``not a == b``: C precedence, ``(not a) == b``
``chained-comparison``         warning  ``a == b == c`` reads ``(a == b) == c``
``self-comparison``            warning  ``x == x``: never changes (and g++ -Werror refuses it)
``raw-condition``              warning  raw target code (``lang="cpp"``): not checked
``legacy-condition``           note     ``if (EXPR) return true;`` read as ``EXPR``
``unknown-action``             error    an action the platform does not offer
``constant-type``              warning  a design constant overriding a platform constant
                                        with a value of another type
=============================  =======  ======================================================

Condition issues are placed at ``FILE:LINE:COL`` of the character they are about, through
:meth:`fsc.model.Source.locate` on the ``cond`` attribute.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from fsc.conditions.analysis import (
    ANALYSIS_CACHE,
    ConditionAnalysis,
    cached_analysis,
)
from fsc.conditions.context import FLOAT, INT, ConditionContext, type_of_value
from fsc.diagnostics import Diagnostic, Severity
from fsc.errors import ModelError
from fsc.model import Transition, parse_literal
from fsc.suggest import suggest


def rules(ctx: Any) -> Iterator[Diagnostic]:
    """Every rule of this module, for :data:`fsc.checker.RULES` (``ctx``: its Context)."""
    yield from rule_conditions(ctx)
    yield from rule_actions(ctx)
    yield from rule_constant_types(ctx)


def rule_conditions(ctx: Any) -> Iterator[Diagnostic]:
    context = ConditionContext.for_design(ctx.machine, ctx.profile)
    # Designs repeat conditions: each distinct one is looked up once per check (and analysed
    # once per session, by the cache of fsc.conditions.analysis, unless caching is off).
    seen: dict[tuple[str, str | None], ConditionAnalysis] = {}
    memo = ANALYSIS_CACHE.maxsize > 0
    for state, transition in ctx.transitions:
        key = (transition.cond, transition.lang)
        analysis = seen.get(key) if memo else None
        if analysis is None:
            analysis = cached_analysis(transition.cond, lang=transition.lang, context=context)
            if memo:
                seen[key] = analysis
        for issue in analysis.issues:
            line, column = _locate(transition, issue.start)
            yield Diagnostic(Severity(issue.severity),
                             f"transition {transition.id!r} of state {state.id!r}: "
                             f"{issue.message}", file=ctx.file, line=line, column=column,
                             element=transition.id, code=issue.code)


def _locate(transition: Transition, offset: int) -> tuple[int | None, int | None]:
    source = transition.source
    if source is None:
        return None, None
    if "cond" not in source.attributes:
        return source.line, source.column
    return source.locate("cond", offset)


def rule_actions(ctx: Any) -> Iterator[Diagnostic]:
    profile = ctx.profile
    if profile is None:
        return  # SPEC section 5: without a platform, actions are not checked
    offered = profile.actions
    for state in ctx.states:
        for action in state.actions:
            if not action.id or action.id in offered:
                continue
            best = suggest(action.id, offered)
            hint = f"; did you mean {best!r}?" if best else ""
            yield Diagnostic(Severity.ERROR, f"state {state.id!r}: unknown action "
                             f"{action.id!r} on platform {profile.name!r}{hint}",
                             element=state.id, code="unknown-action",
                             **ctx.where(action, "id"))


def rule_constant_types(ctx: Any) -> Iterator[Diagnostic]:
    profile = ctx.profile
    if profile is None:
        return
    for constant in ctx.machine.constants:
        declared = profile.constants.get(constant.id)
        if declared is None:
            continue
        try:
            mine = type_of_value(parse_literal(constant.expr))
        except ModelError:
            continue  # fsc.checker reports it (bad-constant)
        if mine != declared.type and not (mine == INT and declared.type == FLOAT):
            yield Diagnostic(Severity.WARNING, f"constant {constant.id!r} is {mine} here but "
                             f"{declared.type} on platform {profile.name!r}; the design's "
                             "value wins", code="constant-type", **ctx.where(constant, "expr"))
