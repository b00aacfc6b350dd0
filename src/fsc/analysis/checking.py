"""The checker with the solver: :func:`check` is :func:`fsc.checker.check` whose shadowing and
reachability rules are proved by the guard analysis instead of read off the structure.

The structural ``shadowed-transition`` (a transition after an unconditional one) and
``unreachable-state`` (no transition leads there) are special cases of the solver's, so the
solver's replace them under the same codes; every other rule is the checker's own.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from fsc import checker
from fsc.analysis.design import DesignAnalysis, Finding, analyse_design, reachable_with
from fsc.analysis.guards import DEFAULT_TIMEOUT_MS
from fsc.diagnostics import Diagnostic, note, warning
from fsc.model import Machine, State

PENDING = "guard-analysis-pending"
"""Code of the note saying that the guard analysis has states left to prove (with a budget)."""


def check(machine: Machine, *, profile: Any | None = None, file: str | None = None,
          solver: bool = True, timeout_ms: int = DEFAULT_TIMEOUT_MS,
          budget_s: float | None = None) -> list[Diagnostic]:
    """Every rule of the checker; with ``solver``, the guard analysis's findings too.

    ``budget_s``: see :func:`fsc.analysis.analyse_design`; when states are left, a
    :data:`PENDING` note says how many (call again to go on: solved states are cached)."""
    if not solver:
        return checker.check(machine, profile=profile, file=file)
    return checker.check(machine, profile=profile, file=file,
                         rules=solver_rules(timeout_ms, budget_s))


def solver_rules(timeout_ms: int = DEFAULT_TIMEOUT_MS, budget_s: float | None = None
                 ) -> list[checker.Rule]:
    """The checker's rules, its shadowing and reachability rules replaced by the solver's."""
    def rule_guards(ctx: checker.Context) -> Iterator[Diagnostic]:
        analysis = analyse_design(ctx.machine, ctx.profile, timeout_ms=timeout_ms,
                                  budget_s=budget_s)
        yield from diagnostics(analysis, ctx)
        if analysis.pending:
            yield note(f"the guard analysis is still proving {analysis.pending} of "
                       f"{analysis.chains} states", code=PENDING, file=ctx.file)
        # sound with states pending too: their transitions are not among those never firing
        yield from unreachable(analysis, ctx)

    replaced = (checker.rule_shadowed, checker.rule_unreachable)
    return [r for r in checker.RULES if r not in replaced] + [rule_guards]


def diagnostics(analysis: DesignAnalysis, ctx: checker.Context) -> Iterator[Diagnostic]:
    """The findings as diagnostics, placed at their element's line in the file."""
    states = {s.id: s for s in reversed(ctx.states)}  # the first of a duplicated id wins
    for finding in analysis.findings:
        state = states.get(finding.state)
        element: Any = state
        if finding.element != finding.state and state is not None:
            element = next((t for t in state.transitions if t.id == finding.element), None)
        yield to_diagnostic(finding, ctx.where(element))


def to_diagnostic(finding: Finding, where: dict) -> Diagnostic:
    return Diagnostic(finding.severity, finding.message, element=finding.element,
                      code=finding.code, related=finding.related, witness=finding.witness,
                      **where)


def unreachable(analysis: DesignAnalysis, ctx: checker.Context) -> Iterator[Diagnostic]:
    """The checker's unreachable states, and those reached only through transitions that can
    never fire (one warning for the outermost such state)."""
    yield from checker.rule_unreachable(ctx)
    start = ctx.machine.initial_state
    if start is None or not analysis.never_fires:
        return
    structurally = ctx.reachable
    proved = ctx.reachable_with(reachable_with(analysis.never_fires))
    incoming: dict[str, list[str]] = {}
    for _, t in ctx.transitions:
        if t.target is not None:
            incoming.setdefault(t.target, []).append(t.id)

    # in document order, with a stack (a recursive inner function is a reference cycle)
    todo: list[State] = list(reversed(ctx.machine.states))
    while todo:
        state = todo.pop()
        if state.id in structurally and state.id not in proved:
            blocked = [f"{tid!r} ({analysis.never_fires[tid]})"
                       for tid in incoming.get(state.id, ()) if tid in analysis.never_fires]
            via = f": {', '.join(blocked)}" if blocked else ""
            yield warning(
                f"state {state.id!r} is unreachable: every way to it from the initial state "
                f"{start.id!r} goes through a transition that can never fire{via}",
                element=state.id, code="unreachable-state",
                related=tuple(tid for tid in incoming.get(state.id, ())
                              if tid in analysis.never_fires),
                **ctx.where(state))
        elif state.id in proved:
            todo.extend(reversed(state.children))
