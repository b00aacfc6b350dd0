"""The design rules of SPEC section 8 (time, parameters, reuse, step order) for
:mod:`fsc.checker`. A design that uses none of section 8 gets nothing from here.

=====================  =======  ===============================================================
code                   level    what
=====================  =======  ===============================================================
``bad-order``          error    ``order`` is neither ``act-decide`` nor ``decide-act``
``unknown-param``      error    a parameter the platform does not declare for the action
``missing-param``      error    a declared parameter without a default that the action lacks
``duplicate-param``    error    a parameter given twice
``param-type``         error    a parameter whose expression has another type (an int is
                                accepted for a float)
(condition codes)      error    a parameter expression that does not parse or names what the
                                platform does not declare (as for conditions)
``state-name``         error    ``state`` used where it means nothing: a design constant named
                                ``state``, or ``state.time``/``state.steps`` in a constant
``end-name``           error    ``state.done``/``state.aborted`` read by a transition of an
                                atomic state (nothing below it can end) or in a parameter
``end-never``          warning  ``state.done``/``state.aborted`` of a composite with no state
                                below it marked ``fsc:end`` so: never true
``include-*``          error    an include that cannot be used, at its ``src``: unreadable
                                (``-unreadable``), platform mismatch (``-platform``), a cycle
                                naming the chain of files (``-cycle``), children of its own
                                (``-children``), no states (``-empty``); and
                                ``unknown-override``, ``override-type``, ``bad-override``,
                                ``duplicate-full-id``
(any)                  any      the included designs' own diagnostics, in their own files
=====================  =======  ===============================================================
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from fsc.conditions.analysis import analyse_expression
from fsc.conditions.context import ConditionContext
from fsc.diagnostics import Diagnostic, Severity, error, warning
from fsc.model import STEP_ORDERS, Action, Param, State
from fsc.suggest import suggest

_STATE_NAME = re.compile(r"(?<![\w.])state\s*\.\s*(time|steps|done|aborted)\b")
_END_NAME = re.compile(r"(?<![\w.])state\s*\.\s*(done|aborted)\b")


def rules(ctx: Any) -> Iterator[Diagnostic]:
    """Every rule of this module (``ctx``: :class:`fsc.checker.Context`)."""
    yield from rule_order(ctx)
    yield from rule_params(ctx)
    yield from rule_state_names(ctx)
    yield from rule_ends(ctx)
    yield from rule_includes(ctx)


def rules_of_included(ctx: Any) -> Iterator[Diagnostic]:
    """The rules for an included design: its includes were resolved with the root's."""
    yield from rule_order(ctx)
    yield from rule_params(ctx)
    yield from rule_state_names(ctx)
    yield from rule_ends(ctx)


def rule_order(ctx: Any) -> Iterator[Diagnostic]:
    order = ctx.machine.order
    if order is not None and order not in STEP_ORDERS:
        best = suggest(order, STEP_ORDERS)
        hint = f"; did you mean {best!r}?" if best else ""
        yield error(f"order={order!r} is not a step order: use {' or '.join(STEP_ORDERS)}"
                    f"{hint}", code="bad-order", **ctx.where(ctx.machine, "order"))


def rule_params(ctx: Any) -> Iterator[Diagnostic]:
    if not any(a.params for s in ctx.states for a in s.actions) and (
            ctx.profile is None or not any(d.params for d in ctx.profile.actions.values())):
        return
    context = ConditionContext.for_design(ctx.machine, ctx.profile)
    for state in ctx.states:
        for action in state.actions:
            yield from _action_params(ctx, context, state, action)


def _action_params(ctx: Any, context: ConditionContext, state: State, action: Action
                   ) -> Iterator[Diagnostic]:
    decl = ctx.profile.actions.get(action.id) if ctx.profile is not None else None
    seen: set[str] = set()
    for param in action.params:
        what = f"state {state.id!r}: action {action.id!r}"
        if param.name in seen:
            yield error(f"{what}: parameter {param.name!r} is given twice", element=state.id,
                        code="duplicate-param", **ctx.where(param, "name"))
            continue
        seen.add(param.name)
        declared = None
        if decl is not None:
            declared = decl.params.get(param.name)
            if declared is None:
                names = ", ".join(decl.params) or "none"
                best = suggest(param.name, decl.params)
                hint = f"; did you mean {best!r}?" if best else ""
                yield error(f"{what} has no parameter {param.name!r} on platform "
                            f"{ctx.profile.name!r} (its parameters: {names}){hint}",
                            element=state.id, code="unknown-param",
                            **ctx.where(param, "name"))
        analysis = analyse_expression(
            param.expr, context=context, expected=declared.type if declared else None,
            what=f"parameter {param.name!r}")
        for issue in analysis.issues:
            line, column = _locate(param, issue.start)
            yield Diagnostic(Severity(issue.severity), f"{what}, parameter {param.name!r}: "
                             f"{issue.message}", file=ctx.file, line=line, column=column,
                             element=state.id, code=issue.code)
    if decl is not None:
        for name, pd in decl.params.items():
            if pd.required and name not in seen:
                yield error(f"state {state.id!r}: action {action.id!r} needs parameter "
                            f"{name!r} ({pd.type}{', ' + pd.unit if pd.unit else ''}): add "
                            f'<param name="{name}" expr="..."/>', element=state.id,
                            code="missing-param", **ctx.where(action, "id"))


def _locate(param: Param, offset: int) -> tuple[int | None, int | None]:
    source = param.source
    if source is None:
        return None, None
    if "expr" not in source.attributes:
        return source.line, source.column
    return source.locate("expr", offset)


def rule_state_names(ctx: Any) -> Iterator[Diagnostic]:
    for constant in ctx.machine.constants:
        if constant.id == "state":
            yield error("'state' is the language's own name (state.time, state.steps): a "
                        "constant cannot be called so", code="state-name",
                        **ctx.where(constant, "id"))
        if _STATE_NAME.search(constant.expr):
            yield error(f"constant {constant.id!r}: state.time and state.steps have a value "
                        "only in conditions and action parameters", code="state-name",
                        **ctx.where(constant, "expr"))
    for state in ctx.states:
        for override in state.overrides:
            if _STATE_NAME.search(override.expr):
                yield error(f"state {state.id!r}: override of {override.name!r}: state.time "
                            "and state.steps have a value only in conditions and action "
                            "parameters", element=state.id, code="state-name",
                            **ctx.where(override, "expr"))


def rule_ends(ctx: Any) -> Iterator[Diagnostic]:
    """``state.done`` / ``state.aborted`` only where something below can end (fsc.ends)."""
    from fsc.ends import END_NAMES, ends_below

    flat = None  # the design with its includes resolved, once an include reads an end
    for state in ctx.states:
        for t in state.transitions:
            if t.lang or not _END_NAME.search(t.cond):
                continue
            below = state
            if state.src is not None:
                flat = flat or _resolved(ctx)
                below = flat.find_state(state.id) if flat is not None else None
            for name, offset in _end_names(t.cond):
                line, column = _at(t, "cond", offset)
                where = {"file": ctx.file, "line": line, "column": column, "element": t.id}
                if not state.children and state.src is None:
                    yield error(f"transition {t.id!r}: state.{name} of state {state.id!r}, "
                                "which is atomic: only a composite state (or an included "
                                "design) can reach a target or aborted state",
                                code="end-name", **where)
                elif below is not None and below.children and \
                        not ends_below(below).marked[END_NAMES[name]]:
                    yield warning(f"transition {t.id!r}: state.{name} is never true: no "
                                  f"state below {state.id!r} is marked "
                                  f"fsc:end=\"{END_NAMES[name]}\"", code="end-never", **where)
        for action in state.actions:
            for param in action.params:
                for name, offset in _end_names(param.expr):
                    line, column = _at(param, "expr", offset)
                    yield error(f"state {state.id!r}: action {action.id!r}, parameter "
                                f"{param.name!r}: state.{name} is read by transitions only",
                                element=state.id, code="end-name", file=ctx.file, line=line,
                                column=column)


def _resolved(ctx: Any):
    """The design with its includes resolved (None when they cannot be: rule_includes says
    why)."""
    from fsc.includes import resolve_includes

    resolution = resolve_includes(ctx.machine, ctx.file, profile=ctx.profile)
    return resolution.machine if resolution.ok else None


def _end_names(text: str) -> list[tuple[str, int]]:
    """Each ``state.done`` / ``state.aborted`` in ``text``: (name, offset)."""
    return [(m.group(1), m.start()) for m in _END_NAME.finditer(text)]


def _at(element: Any, attribute: str, offset: int) -> tuple[int | None, int | None]:
    source = element.source
    if source is None:
        return None, None
    if attribute not in source.attributes:
        return source.line, source.column
    return source.locate(attribute, offset)


def rule_includes(ctx: Any) -> Iterator[Diagnostic]:
    """Resolve the includes (relative to the design's file) and check each included design
    once, in its own file."""
    if not any(s.src is not None for s in ctx.states):
        return
    from fsc.checker import check
    from fsc.includes import resolve_includes

    resolution = resolve_includes(ctx.machine, ctx.file, profile=ctx.profile)
    yield from resolution.diagnostics
    if resolution.ok:
        yield from _duplicate_full_ids(ctx, resolution.machine)
    checked: set[Path] = set()
    for included in resolution.includes:
        if included.path in checked:
            continue
        checked.add(included.path)
        file = str(included.path)
        yield from (d.at(file) if d.file is None else d for d in included.diagnostics)
        from fsc.checker import RULES

        own = [r for r in RULES if r is not rules] + [rules_of_included]
        yield from check(included.machine, profile=ctx.profile, file=file, rules=own)


def _duplicate_full_ids(ctx: Any, flat) -> Iterator[Diagnostic]:
    seen: dict[str, str] = {}
    for state in flat.all_states():
        kinds = [("state", state.id)] + [("transition", t.id) for t in state.transitions]
        for kind, full in kinds:
            key = f"{kind}:{full}"
            if key in seen and "." in full:  # the design's own: rule_duplicates
                yield error(f"two {kind}s have the full id {full!r} once includes are "
                            "resolved", element=full, code="duplicate-full-id",
                            **ctx.where(ctx.machine))
            seen[key] = full
