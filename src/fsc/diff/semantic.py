"""What changed between two designs, as a user thinks of it (not as the XML changed).

:func:`diff_machines` pairs the elements of the two designs (:mod:`fsc.diff.matching`) and
lists a :class:`Change` per thing that differs: states and transitions added, removed, renamed
or moved to another parent; conditions changed (as condition text; a change of spelling only,
``and`` for ``&&``, is told apart); targets; priorities reordered; actions and their arguments;
included designs; constants; the design's name, platform, initial state and step order.
Changes of position and size alone are summed up in one :class:`LayoutSummary`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from fsc.diff.matching import Matching, condition_key, match
from fsc.model import Action, Machine, Param, State, Transition


@dataclass(frozen=True)
class Change:
    """One difference, with the words to say it."""

    element: str
    """``state``, ``transition``, ``constant`` or ``design``."""
    kind: str
    """``added``, ``removed``, ``renamed``, ``moved``, ``actions``, ``initial``, ``include``,
    ``target``, ``condition``, ``lang``, ``priority``, ``value``, ``name``, ``platform``,
    ``order``."""
    id: str
    """The element's id in the new design (in the old one when it was removed)."""
    message: str
    old: Any = None
    new: Any = None
    note: str | None = None
    behaviour: bool = True
    """False when the design behaves the same (a condition spelled otherwise)."""

    def to_json_dict(self) -> dict[str, Any]:
        data: dict[str, Any] = {"element": self.element, "kind": self.kind, "id": self.id,
                                "message": self.message, "old": self.old, "new": self.new,
                                "behaviour": self.behaviour}
        if self.note is not None:
            data["note"] = self.note
        return data


@dataclass
class LayoutSummary:
    """States whose place or size alone changed (ids in the new design)."""

    moved: list[str] = field(default_factory=list)
    resized: list[str] = field(default_factory=list)

    def __bool__(self) -> bool:
        return bool(self.moved or self.resized)

    @property
    def message(self) -> str:
        parts = []
        if self.moved:
            parts.append(f"{_count(len(self.moved), 'state')} moved ({', '.join(self.moved)})")
        if self.resized:
            parts.append(f"{_count(len(self.resized), 'state')} resized "
                         f"({', '.join(self.resized)})")
        return "; ".join(parts)


@dataclass
class DesignDiff:
    changes: list[Change]
    layout: LayoutSummary
    matching: Matching

    @property
    def same(self) -> bool:
        return not self.changes and not self.layout

    @property
    def behaviour_changed(self) -> bool:
        return any(c.behaviour for c in self.changes)

    def status_of_new(self) -> dict[str, str]:
        """New state and transition id -> ``added`` or ``changed`` (the designer colours them)."""
        status: dict[str, str] = {}
        for c in self.changes:
            if c.element not in ("state", "transition") or c.kind == "removed":
                continue
            if c.kind == "added":
                status[c.id] = "added"
            else:
                status.setdefault(c.id, "changed")
        return status

    def removed(self) -> list[Change]:
        return [c for c in self.changes if c.kind == "removed"]

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "same": self.same,
            "behaviour_changed": self.behaviour_changed,
            "changes": [c.to_json_dict() for c in self.changes],
            "layout": {"moved": self.layout.moved, "resized": self.layout.resized},
            "renamed": {
                "states": {o: n for o, n in self.matching.states.items() if o != n},
                "transitions": {o: n for o, n in self.matching.transitions.items() if o != n},
            },
        }


EquivalenceProver = Callable[[str, str, Machine], tuple[bool | None, str | None]]
"""(old condition, new condition, new machine) -> (proved equivalent: True, False or None for
unknown; a note to show with the change or None)."""


def solver_prover(profile: Any = None) -> EquivalenceProver:
    """The analysis's solver (:func:`fsc.analysis.equivalent`) as an EquivalenceProver, with
    the new design's constants and ``profile``'s field types."""
    from fsc.analysis import equivalent
    from fsc.conditions import ConditionContext

    contexts: dict[int, ConditionContext] = {}

    def prove(old_text: str, new_text: str, machine: Machine) -> tuple[bool | None, str | None]:
        context = contexts.get(id(machine))
        if context is None:
            context = contexts[id(machine)] = ConditionContext.for_design(machine, profile)
        verdict = equivalent(old_text, new_text, context)
        if verdict.proved is True:
            return True, "proved equivalent by the solver"
        if verdict.proved is False and verdict.witness:
            values = ", ".join(f"{name} = {_literal_text(value)}"
                               for name, value in verdict.witness)
            return False, f"they differ, e.g. when {values}"
        return verdict.proved, None

    return prove


def _literal_text(value: Any) -> str:
    return str(value).lower() if isinstance(value, bool) else str(value)


def diff_machines(old: Machine, new: Machine, *,
                  prove_equivalent: EquivalenceProver | None = None) -> DesignDiff:
    """Every difference between ``old`` and ``new`` (see the module)."""
    m = match(old, new)
    changes: list[Change] = []
    layout = LayoutSummary()
    changes += _design_changes(old, new, m)
    changes += _constant_changes(old, new)
    changes += _state_changes(old, new, m, layout)
    changes += _transition_changes(old, new, m, prove_equivalent)
    return DesignDiff(changes, layout, m)


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _or_none(value: str | None, none: str = "none") -> str:
    return none if value is None else value


# ---- the design and its constants -------------------------------------------------------


def _design_changes(old: Machine, new: Machine, m: Matching) -> list[Change]:
    found = []
    if old.name != new.name:
        found.append(Change("design", "name", new.name,
                            f"design renamed {old.name!r} -> {new.name!r}", old.name, new.name))
    if old.platform != new.platform:
        found.append(Change("design", "platform", new.name,
                            f"platform {_or_none(old.platform)} -> {_or_none(new.platform)}",
                            old.platform, new.platform))
    old_initial = old.initial_state.id if old.initial_state else None
    new_initial = new.initial_state.id if new.initial_state else None
    if m.new_state(old_initial) != new_initial:
        found.append(Change("design", "initial", new.name,
                            f"initial state {_or_none(old_initial)} -> {_or_none(new_initial)}",
                            old_initial, new_initial))
    if old.step_order != new.step_order:
        found.append(Change("design", "order", new.name,
                            f"step order {old.step_order} -> {new.step_order}",
                            old.step_order, new.step_order))
    return found


def _constant_changes(old: Machine, new: Machine) -> list[Change]:
    found = []
    before = {c.id: c.expr for c in old.constants}
    after = {c.id: c.expr for c in new.constants}
    for cid, expr in after.items():
        if cid not in before:
            found.append(Change("constant", "added", cid, f"constant {cid} = {expr} added",
                                None, expr))
        elif _literal(before[cid]) != _literal(expr):
            found.append(Change("constant", "value", cid,
                                f"constant {cid}: {before[cid]} -> {expr}", before[cid], expr))
    for cid, expr in before.items():
        if cid not in after:
            found.append(Change("constant", "removed", cid,
                                f"constant {cid} removed (was {expr})", expr, None))
    return found


def _literal(expr: str) -> Any:
    from fsc.model import parse_literal

    try:
        value = parse_literal(expr)
    except Exception:  # a malformed literal is compared as written (the checker reports it)
        return expr.strip()
    return (type(value) is bool, value)


# ---- states -------------------------------------------------------------------------------


def action_text(action: Action) -> str:
    """``GoToPose`` or ``GoToPose(x=robot.ball.x, speed=0.5)``."""
    if not action.params:
        return action.id
    return f"{action.id}({_params_text(action.params)})"


def _params_text(params: list[Param]) -> str:
    return ", ".join(f"{p.name}={' '.join(p.expr.split())}" for p in params)


def _actions_text(state: State) -> str:
    return ", ".join(action_text(a) for a in state.actions) or "none"


def _parents(machine: Machine) -> dict[str, str | None]:
    parents: dict[str, str | None] = {s.id: None for s in machine.states}
    for state in machine.all_states():
        for child in state.children:
            parents[child.id] = state.id
    return parents


def _where(parent: str | None) -> str:
    return "top level" if parent is None else parent


def _state_changes(old: Machine, new: Machine, m: Matching,
                   layout: LayoutSummary) -> list[Change]:
    found: list[Change] = []
    old_states = {s.id: s for s in old.all_states()}
    old_parents, new_parents = _parents(old), _parents(new)
    new_of_old = m.states
    old_of_new = {n: o for o, n in new_of_old.items()}
    for state in new.all_states():
        sid = state.id
        if sid not in old_of_new:
            where = _where(new_parents[sid])
            found.append(Change("state", "added", sid,
                                f"state {sid} added ({where}; actions {_actions_text(state)})",
                                None, sid))
            continue
        before = old_states[old_of_new[sid]]
        if before.id != sid:
            found.append(Change("state", "renamed", sid,
                                f"state {before.id} renamed to {sid}", before.id, sid))
        old_parent = m.new_state(old_parents[before.id])
        if old_parents[before.id] is not None and old_parent is None:
            old_parent = old_parents[before.id]  # the old parent is gone
        if old_parent != new_parents[sid]:
            found.append(Change("state", "moved", sid,
                                f"state {sid} moved from {_where(old_parent)} to "
                                f"{_where(new_parents[sid])}", old_parent, new_parents[sid]))
        old_actions = [action_text(a) for a in before.actions]
        new_actions = [action_text(a) for a in state.actions]
        if old_actions != new_actions:
            found.append(Change("state", "actions", sid,
                                f"state {sid}: actions {_actions_text(before)} -> "
                                f"{_actions_text(state)}", old_actions, new_actions))
        old_initial = before.initial_child.id if before.initial_child else None
        new_initial = state.initial_child.id if state.initial_child else None
        if (old_initial, new_initial) != (None, None) and m.new_state(old_initial) != new_initial:
            found.append(Change("state", "initial", sid,
                                f"state {sid}: initial child {_or_none(old_initial)} -> "
                                f"{_or_none(new_initial)}", old_initial, new_initial))
        if before.src != state.src or _params_text(before.overrides) != \
                _params_text(state.overrides):
            def reuse(s: State) -> str:
                if s.src is None:
                    return "no design"
                return s.src + (f" ({_params_text(s.overrides)})" if s.overrides else "")
            found.append(Change("state", "include", sid,
                                f"state {sid}: reuses {reuse(before)} -> {reuse(state)}",
                                before.src, state.src))
        if (before.x, before.y) != (state.x, state.y):
            layout.moved.append(sid)
        if (before.w, before.h) != (state.w, state.h):
            layout.resized.append(sid)
    for sid in old_states:
        if sid not in new_of_old:
            found.append(Change("state", "removed", sid, f"state {sid} removed", sid, None))
    return found


# ---- transitions --------------------------------------------------------------------------


def _condition_text(t: Transition) -> str:
    text = " ".join(t.cond.split())
    if not text:
        return "always"
    return f"{text} [{t.lang}]" if t.lang else text


def _transition_changes(old: Machine, new: Machine, m: Matching,
                        prove: EquivalenceProver | None) -> list[Change]:
    found: list[Change] = []
    old_transitions = {t.id: (s, t) for s, t in old.all_transitions()}
    old_of_new = {n: o for o, n in m.transitions.items()}
    for source, t in new.all_transitions():
        tid = t.id
        place = f"priority {source.transitions.index(t) + 1} of {len(source.transitions)}"
        if tid not in old_of_new:
            found.append(Change(
                "transition", "added", tid,
                f"transition {tid} added: {source.id} -> {_or_none(t.target, 'itself')} "
                f"when {_condition_text(t)} ({place})", None, tid))
            continue
        old_source, before = old_transitions[old_of_new[tid]]
        if before.id != tid:
            found.append(Change("transition", "renamed", tid,
                                f"transition {before.id} renamed to {tid}", before.id, tid))
        if m.states.get(old_source.id) != source.id:
            found.append(Change("transition", "moved", tid,
                                f"transition {tid} moved from state {old_source.id} to "
                                f"{source.id}", old_source.id, source.id))
        same_target = (before.target is None and t.target is None) or (
            before.target is not None and m.states.get(before.target) == t.target)
        if not same_target:
            found.append(Change("transition", "target", tid,
                                f"transition {tid}: target {_or_none(before.target)} -> "
                                f"{_or_none(t.target)}", before.target, t.target))
        if before.lang != t.lang:
            found.append(Change("transition", "lang", tid,
                                f"transition {tid}: condition language "
                                f"{_or_none(before.lang, 'fsc')} -> {_or_none(t.lang, 'fsc')}",
                                before.lang, t.lang))
        if before.cond != t.cond:
            found.append(_condition_change(tid, before, t, new, prove))
    found += _priority_changes(old, new, m)
    for tid, (source, t) in old_transitions.items():
        if tid not in m.transitions:
            found.append(Change(
                "transition", "removed", tid,
                f"transition {tid} removed (was {source.id} -> {_or_none(t.target, 'itself')} "
                f"when {_condition_text(t)})", tid, None))
    return found


def _condition_change(tid: str, before: Transition, after: Transition, new: Machine,
                      prove: EquivalenceProver | None) -> Change:
    old_text, new_text = " ".join(before.cond.split()), " ".join(after.cond.split())
    if before.lang == after.lang and old_text == new_text:
        return Change("transition", "condition", tid,
                      f"transition {tid}: condition re-spaced (same text)",
                      before.cond, after.cond, behaviour=False)
    if before.lang == after.lang and condition_key(before) == condition_key(after):
        return Change("transition", "condition", tid,
                      f"transition {tid}: condition {_condition_text(before)} -> "
                      f"{_condition_text(after)}", before.cond, after.cond,
                      note="the same expression spelled otherwise", behaviour=False)
    proved, note = None, None
    if prove is not None and before.lang is None and after.lang is None:
        proved, note = prove(before.cond, after.cond, new)
    return Change("transition", "condition", tid,
                  f"transition {tid}: condition {_condition_text(before)} -> "
                  f"{_condition_text(after)}", before.cond, after.cond, note=note,
                  behaviour=proved is not True)


def _priority_changes(old: Machine, new: Machine, m: Matching) -> list[Change]:
    """A state whose transitions kept in both designs are checked in another order."""
    found = []
    old_of_new_state = {n: o for o, n in m.states.items()}
    old_states = {s.id: s for s in old.all_states()}
    for state in new.all_states():
        if state.id not in old_of_new_state:
            continue
        before = old_states[old_of_new_state[state.id]]
        kept_old = [m.transitions[t.id] for t in before.transitions if t.id in m.transitions]
        now = [t.id for t in state.transitions]
        kept_new = [t for t in now if t in set(kept_old)]
        kept_old = [t for t in kept_old if t in set(kept_new)]
        if kept_old != kept_new:
            found.append(Change("state", "priority", state.id,
                                f"state {state.id}: priorities {', '.join(kept_old)} -> "
                                f"{', '.join(kept_new)}", kept_old, kept_new))
    return found
