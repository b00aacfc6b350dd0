"""Every design rule, as diagnostics: ``check(machine) -> list[Diagnostic]``.

The checker is a list of rule functions (:data:`RULES`). Each takes a :class:`Context` (the
machine, the platform profile if any, the file name) and yields diagnostics; each diagnostic
has a stable ``code``, the id of the element concerned and the element's position in the file
(from :class:`fsc.model.Source`). Rules never raise on a broken design: the readers keep
whatever the file holds, and the rules say what is wrong with it.

Structural rules (this module):

=========================  =======  ==========================================================
code                       level    what
=========================  =======  ==========================================================
``no-states``              error    the machine has no state at all
``invalid-id``             error    a state, transition, action or constant id that is not an
                                    identifier ``[A-Za-z_][A-Za-z0-9_]*`` (or is missing)
``duplicate-id``           error    two states, two transitions or two constants share an id
``unknown-target``         error    a transition's target names no state
``unknown-initial``        error    the machine's or a composite state's ``initial`` names no
                                    state it could enter
``initial-on-atomic``      warning  ``initial`` on a state without children (ignored)
``bad-constant``           error    a constant whose ``expr`` is not a literal (or an int
                                    outside 64 bits)
``too-deep-nesting``       error    states nested deeper than ``MAX_STATE_DEPTH`` (250): such
                                    a design cannot be saved, exported and read back
``targetless-transition``  warning  a transition without a target (taken, it stays put)
``shadowed-transition``    warning  a transition after an unconditional one of the same state
``unreachable-state``      warning  no sequence of transitions leads to the state
=========================  =======  ==========================================================

Condition and action rules (the condition language, the platform profile) and the rules of
SPEC section 8 (:mod:`fsc.behaviour_rules`: parameters, step order, includes) are added to
:data:`RULES` by their own modules.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from fsc.behaviour_rules import rules as behaviour_rules
from fsc.conditions.design import rules as condition_rules
from fsc.diagnostics import Diagnostic, Severity, error, sort_key, warning
from fsc.errors import ModelError
from fsc.io.xmlsafe import gc_paused
from fsc.model import (
    MAX_STATE_DEPTH,
    Machine,
    Source,
    State,
    Transition,
    is_identifier,
    parse_literal,
)


@dataclass
class Context:
    """What every rule sees."""

    machine: Machine
    profile: Any | None = None
    """The platform profile (``fsc.platform.Profile``) or None for a design without one."""
    file: str | None = None

    @cached_property
    def states(self) -> list[State]:
        """Every state, nested ones included, in document order (walked once per check)."""
        return list(self.machine.all_states())

    @property
    def transitions(self) -> Iterator[tuple[State, Transition]]:
        """Every (state, transition), in document order. A generator, not a list: 15,000
        pairs kept alive at once would set off the garbage collector over the whole heap."""
        return ((s, t) for s in self.states for t in s.transitions)

    @cached_property
    def _index(self) -> _StateIndex:
        return _StateIndex(self.machine)

    @cached_property
    def reachable(self) -> set[str]:
        """:func:`reachable_states` of the machine (found once per check: two rules ask)."""
        return self._index.reachable(self.machine)

    def reachable_with(self, can_fire: Callable[[Transition], bool]) -> set[str]:
        """:func:`reachable_states` with ``can_fire``, on the states indexed once per check."""
        return self._index.reachable(self.machine, can_fire)

    def where(self, element: Any, attribute: str | None = None) -> dict:
        """``file``, ``line``, ``column`` keywords for a diagnostic about ``element``."""
        source: Source | None = getattr(element, "source", None)
        if source is None:
            return {"file": self.file}
        line, column = source.of(attribute) if attribute else (source.line, source.column)
        return {"file": self.file, "line": line, "column": column}


Rule = Callable[[Context], Iterable[Diagnostic]]


def _unconditional(transition: Transition) -> bool:
    """True when the transition's condition is empty: always true (SPEC section 2)."""
    return transition.lang is None and not transition.cond.strip()


# ---- rules -----------------------------------------------------------------------------------


def rule_no_states(ctx: Context) -> Iterator[Diagnostic]:
    if not ctx.machine.states:
        yield error("the machine has no states: add at least one", code="no-states",
                    **ctx.where(ctx.machine))


def rule_identifiers(ctx: Context) -> Iterator[Diagnostic]:
    def bad(what: str, text: str, element: Any, owner: str | None) -> Diagnostic:
        if not text:
            message = f"{what} without an id"
        else:
            message = (f"{what} id {text!r} is not a valid identifier: use letters, digits "
                       "and '_', not starting with a digit")
        return error(message, element=owner, code="invalid-id", **ctx.where(element, "id"))

    for state in ctx.states:
        if not is_identifier(state.id):
            yield bad("state", state.id, state, state.id)
        for transition in state.transitions:
            if not is_identifier(transition.id):
                yield bad("transition", transition.id, transition, transition.id)
        for action in state.actions:
            if not is_identifier(action.id):
                yield bad(f"action of state {state.id!r}", action.id, action, state.id)
    for constant in ctx.machine.constants:
        if not is_identifier(constant.id):
            yield bad("constant", constant.id, constant, None)


def rule_duplicates(ctx: Context) -> Iterator[Diagnostic]:
    groups: list[tuple[str, Iterable[Any]]] = [
        ("state", ctx.states),
        ("transition", (t for _, t in ctx.transitions)),
        ("constant", ctx.machine.constants),
    ]
    for what, elements in groups:
        first: dict[str, Any] = {}
        for element in elements:
            if not element.id:
                continue  # reported as a missing id
            if element.id in first:
                earlier = getattr(first[element.id], "source", None)
                at = f" (first defined on line {earlier.line})" if earlier else ""
                yield error(f"duplicate {what} id {element.id!r}{at}",
                            element=element.id if what != "constant" else None,
                            code="duplicate-id", **ctx.where(element, "id"))
            else:
                first[element.id] = element


def rule_targets(ctx: Context) -> Iterator[Diagnostic]:
    ids = {s.id for s in ctx.states}
    for state, transition in ctx.transitions:
        if transition.target is None:
            yield warning(
                f"transition {transition.id!r} of state {state.id!r} has no target: "
                "taken, it leaves the state unchanged and later transitions are not tried",
                element=transition.id, code="targetless-transition", **ctx.where(transition))
        elif transition.target not in ids:
            yield error(
                f"transition {transition.id!r} targets {transition.target!r}, "
                "which is not a state", element=transition.id, code="unknown-target",
                **ctx.where(transition, "target"))


def rule_initial(ctx: Context) -> Iterator[Diagnostic]:
    m = ctx.machine
    if m.initial is not None and m.states and m.initial_state is None:
        nested = m.find_state(m.initial) is not None
        why = "a nested state; the machine's initial state must be a top-level state" \
            if nested else "not a state"
        yield error(f"initial state {m.initial!r} is {why}", code="unknown-initial",
                    **ctx.where(m, "initial"))
    for state in ctx.states:
        if state.initial is None:
            continue
        if not state.children:
            yield warning(
                f"state {state.id!r} has no child states, so its initial {state.initial!r} "
                "is ignored", element=state.id, code="initial-on-atomic",
                **ctx.where(state, "initial"))
        elif all(child.id != state.initial for child in state.children):
            yield error(
                f"initial {state.initial!r} of state {state.id!r} is not one of its child "
                "states", element=state.id, code="unknown-initial",
                **ctx.where(state, "initial"))


def rule_constants(ctx: Context) -> Iterator[Diagnostic]:
    for constant in ctx.machine.constants:
        try:
            parse_literal(constant.expr)
        except ModelError as exc:
            yield error(f"constant {constant.id!r}: {exc}", code="bad-constant",
                        **ctx.where(constant, "expr"))


def rule_nesting(ctx: Context) -> Iterator[Diagnostic]:
    level: list[State] = list(ctx.machine.states)
    for _ in range(MAX_STATE_DEPTH):
        level = [c for s in level for c in s.children]
    if level:  # the first state one level too deep
        yield error(f"state {level[0].id!r} is nested {MAX_STATE_DEPTH + 1} deep; at most "
                    f"{MAX_STATE_DEPTH} levels can be saved, exported and read back",
                    element=level[0].id, code="too-deep-nesting", **ctx.where(level[0]))


def rule_shadowed(ctx: Context) -> Iterator[Diagnostic]:
    for state in ctx.states:
        blocker: Transition | None = None
        for transition in state.transitions:
            if blocker is not None:
                yield warning(
                    f"transition {transition.id!r} can never fire: the earlier transition "
                    f"{blocker.id!r} of state {state.id!r} has no condition and is always "
                    "taken first", element=transition.id, code="shadowed-transition",
                    **ctx.where(transition))
            elif _unconditional(transition):
                blocker = transition


def reachable_states(machine: Machine,
                     can_fire: Callable[[Transition], bool] | None = None) -> set[str]:
    """Ids of the states some sequence of steps can make active (SPEC section 2).

    Entering a state makes its ancestors active and enters its initial descendants; every
    state of the active chain offers its transitions (those ``can_fire`` allows, when given).
    """
    return _StateIndex(machine).reachable(machine, can_fire)


class _StateIndex:
    """Each state by id (the first of a duplicated id) and its parent's id."""

    def __init__(self, machine: Machine) -> None:
        self.by_id: dict[str, State] = {}
        self.parent: dict[str, str | None] = {}
        for top in machine.states:
            for s in top.walk():
                self.by_id.setdefault(s.id, s)
                for child in s.children:
                    self.parent.setdefault(child.id, s.id)
            self.parent.setdefault(top.id, None)

    def reachable(self, machine: Machine,
                  can_fire: Callable[[Transition], bool] | None = None) -> set[str]:
        by_id, parent = self.by_id, self.parent
        start = machine.initial_state
        if start is None:
            return set()
        reached: set[str] = set()
        todo = [start.id]
        while todo:
            state_id = todo.pop()
            if state_id in reached or state_id not in by_id:
                continue
            reached.add(state_id)
            state = by_id[state_id]
            up = parent.get(state_id)
            if up is not None:
                todo.append(up)
            first = state.initial_child
            if first is not None:
                todo.append(first.id)
            todo.extend(t.target for t in state.transitions
                        if t.target is not None and (can_fire is None or can_fire(t)))
        return reached


def rule_unreachable(ctx: Context) -> Iterator[Diagnostic]:
    reached = ctx.reachable
    start = ctx.machine.initial_state
    if not reached or start is None:
        return  # no states or no usable initial state: reported by other rules

    # in document order, with a stack: a recursive inner function would be a reference
    # cycle holding the check's objects until the garbage collector comes by
    todo = list(reversed(ctx.machine.states))
    while todo:
        state = todo.pop()
        if state.id not in reached:
            # Children of an unreachable state are unreachable too: one warning is enough.
            inside = " (nor any state inside it)" if state.children else ""
            yield warning(
                f"state {state.id!r} is unreachable: no sequence of transitions leads "
                f"to it from the initial state {start.id!r}{inside}",
                element=state.id, code="unreachable-state", **ctx.where(state))
        else:
            todo.extend(reversed(state.children))


RULES: list[Rule] = [
    rule_no_states,
    rule_identifiers,
    rule_duplicates,
    rule_initial,
    rule_targets,
    rule_constants,
    rule_nesting,
    rule_shadowed,
    rule_unreachable,
    condition_rules,  # conditions, actions and constant types (fsc.conditions.design)
    behaviour_rules,  # parameters, step order, includes (fsc.behaviour_rules)
]


def check(machine: Machine, *, profile: Any | None = None, file: str | None = None,
          rules: Iterable[Rule] | None = None) -> list[Diagnostic]:
    """Run every rule (or ``rules``); diagnostics sorted by position in the file, errors
    before warnings."""
    ctx = Context(machine, profile, file)
    found: list[Diagnostic] = []
    # a big design's check makes some hundred thousand objects, and after an edit (the
    # chains found in the cache) none of them is cyclic garbage: the collector's passes
    # over them (and over the whole heap of a designer window) cost a third of the check
    with gc_paused():
        for rule in RULES if rules is None else rules:
            found.extend(rule(ctx))
    return sorted(found, key=sort_key)


def count(diagnostics: Iterable[Diagnostic]) -> dict[Severity, int]:
    totals = dict.fromkeys(Severity, 0)
    for d in diagnostics:
        totals[d.severity] += 1
    return totals
