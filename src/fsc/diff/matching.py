"""Which state and transition of the old design is which of the new one.

Ids are the first clue: an element whose id is in both designs is the same element (it may have
moved or changed). The elements left over on each side are paired by *structure*: a state
renamed in the designer keeps its actions, its transitions (and their ids), the transitions
into it, its parent and usually its place; a renamed transition keeps its source, its target
and its condition. Pairs are formed greedily, best first, and the state pass repeats while it
finds new pairs, because a new pair makes the transitions between the paired states comparable.

Nothing here reads files or knows about output: :func:`match` takes two machines and gives a
:class:`Matching` of old id -> new id.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Hashable
from dataclasses import dataclass, field

from fsc.conditions import analyse_condition
from fsc.model import Machine, State, Transition

STATE_SIMILARITY = 0.5
"""Two leftover states pair when more than this share of their features agree."""


@dataclass
class Matching:
    """old id -> new id for every state and transition present in both designs."""

    states: dict[str, str] = field(default_factory=dict)
    transitions: dict[str, str] = field(default_factory=dict)

    def new_state(self, old_id: str | None) -> str | None:
        """The new id of an old state id (None: no such state in the new design)."""
        return None if old_id is None else self.states.get(old_id)


def condition_key(transition: Transition) -> Hashable:
    """What a condition means up to spelling: ``a and b`` and ``a && b`` give the same key.

    The parsed expression (spans and spellings take no part in its equality); raw target
    code and text that does not parse are compared as written, blanks squeezed.
    """
    text = transition.cond
    if transition.lang is None and text.strip():
        analysis = analyse_condition(text)
        if analysis.expr is not None:
            return analysis.expr
    return f"{transition.lang or ''}:{' '.join(text.split())}"


@dataclass
class _StateFacts:
    """What identifies a state apart from its id, for pairing leftovers."""

    state: State
    parent: str | None
    actions: tuple[str, ...]
    outgoing: list[tuple[str, str | None, Hashable]]
    """(transition id, target id, condition key) of each outgoing transition."""
    incoming: list[tuple[str, str, Hashable]]
    """(transition id, source id, condition key) of each transition into the state."""
    children: tuple[str, ...]


def _facts(machine: Machine) -> dict[str, _StateFacts]:
    facts: dict[str, _StateFacts] = {}
    parents: dict[str, str | None] = {s.id: None for s in machine.states}
    for state in machine.all_states():
        for child in state.children:
            parents[child.id] = state.id
    for state in machine.all_states():
        facts[state.id] = _StateFacts(
            state, parents.get(state.id), tuple(a.id for a in state.actions),
            [(t.id, t.target, condition_key(t)) for t in state.transitions], [],
            tuple(c.id for c in state.children))
    for state in machine.all_states():
        for t in state.transitions:
            if t.target in facts:
                facts[t.target].incoming.append((t.id, state.id, condition_key(t)))
    return facts


def _multiset_overlap(a: list, b: list) -> int:
    return sum((Counter(a) & Counter(b)).values())


def _state_score(old: _StateFacts, new: _StateFacts, m: Matching,
                 transition_ids: set[str]) -> float:
    """The share (0..1) of the old state's features that the new state has too."""
    agree = total = 0.0

    def feature(weight: float, same: float) -> None:
        nonlocal agree, total
        total += weight
        agree += weight * same

    feature(0.5, old.parent is None and new.parent is None
            or (old.parent is not None and m.states.get(old.parent) == new.parent))
    if old.actions or new.actions:
        longest = max(len(old.actions), len(new.actions))
        feature(2.0, _multiset_overlap(list(old.actions), list(new.actions)) / longest)
    feature(1.0, (old.state.x, old.state.y) == (new.state.x, new.state.y))

    def mapped_out(f: _StateFacts, mapped: bool) -> list[tuple[str | None, Hashable]]:
        return [(m.new_state(t) if mapped else t, c) for _, t, c in f.outgoing]

    def mapped_in(f: _StateFacts, mapped: bool) -> list[tuple[str | None, Hashable]]:
        return [(m.new_state(s) if mapped else s, c) for _, s, c in f.incoming]

    for old_list, new_list, old_ids, new_ids in (
        (mapped_out(old, True), mapped_out(new, False),
         [t for t, _, _ in old.outgoing], [t for t, _, _ in new.outgoing]),
        (mapped_in(old, True), mapped_in(new, False),
         [t for t, _, _ in old.incoming], [t for t, _, _ in new.incoming]),
    ):
        longest = max(len(old_list), len(new_list))
        if longest:
            feature(float(longest), _multiset_overlap(old_list, new_list) / longest)
            # Transitions that kept their ids across a state rename say the most.
            kept = len(set(old_ids) & set(new_ids) & transition_ids)
            feature(float(longest), kept / longest)
    if old.children or new.children:
        longest = max(len(old.children), len(new.children))
        mapped = [m.states.get(c) for c in old.children]
        feature(float(longest), _multiset_overlap(mapped, list(new.children)) / longest)
    return agree / total if total else 0.0


def match(old: Machine, new: Machine) -> Matching:
    """Pair the states and transitions of ``old`` with those of ``new`` (see the module)."""
    m = Matching()
    old_facts, new_facts = _facts(old), _facts(new)
    for state_id in old_facts:
        if state_id in new_facts:
            m.states[state_id] = state_id
    old_transitions = {t.id: (s, t) for s, t in old.all_transitions()}
    new_transitions = {t.id: (s, t) for s, t in new.all_transitions()}
    common_transitions = set(old_transitions) & set(new_transitions)

    while True:
        left_old = [s for s in old_facts if s not in m.states]
        taken = set(m.states.values())
        left_new = [s for s in new_facts if s not in taken]
        scored = sorted(
            ((_state_score(old_facts[a], new_facts[b], m, common_transitions), i, j, a, b)
             for i, a in enumerate(left_old) for j, b in enumerate(left_new)),
            key=lambda item: (-item[0], item[1], item[2]))
        paired = False
        used_old: set[str] = set()
        used_new: set[str] = set()
        for score, _, _, a, b in scored:
            if score <= STATE_SIMILARITY:
                break
            if a in used_old or b in used_new:
                continue
            m.states[a] = b
            used_old.add(a)
            used_new.add(b)
            paired = True
        if not paired:
            break

    for transition_id in common_transitions:
        m.transitions[transition_id] = transition_id
    left_old_t = [t for t in old_transitions if t not in m.transitions]
    left_new_t = [t for t in new_transitions if t not in common_transitions]
    candidates = []
    for i, a in enumerate(left_old_t):
        source_a, ta = old_transitions[a]
        for j, b in enumerate(left_new_t):
            source_b, tb = new_transitions[b]
            if m.states.get(source_a.id) != source_b.id:
                continue
            same_target = m.new_state(ta.target) == tb.target
            same_cond = condition_key(ta) == condition_key(tb)
            same_place = source_a.transitions.index(ta) == source_b.transitions.index(tb)
            score = 2 * same_target + 2 * same_cond + same_place
            if same_target or same_cond:
                candidates.append((-score, i, j, a, b))
    used_old_t: set[str] = set()
    used_new_t: set[str] = set()
    for _, _, _, a, b in sorted(candidates):
        if a in used_old_t or b in used_new_t:
            continue
        m.transitions[a] = b
        used_old_t.add(a)
        used_new_t.add(b)
    return m
