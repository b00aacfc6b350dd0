"""Design equality modulo layout, for round trips through other languages.

Two designs are *equal* when :func:`design_key` gives the same value: the same name, initial
state, platform, step order, constants (values compared as literals), and the same states in
the same order with the same ids, initial children, includes and overrides, end markings,
actions with their arguments and transitions (ids, targets, order, raw language) -- conditions
and argument expressions compared as syntax trees, so spelling (``and`` for ``&&``,
parentheses, spaces) does not count, raw code compared as its text with spaces normalised and
outer parentheses dropped.
Layout is left out: positions, sizes, colours, collapsed composites and notes on the canvas.
"""

from __future__ import annotations

from fsc.conditions.errors import ConditionError
from fsc.conditions.parser import parse_condition
from fsc.model import Machine, State, parse_literal


def raw_key(text: str) -> str:
    """Raw code with spaces normalised and parentheses around the whole of it removed
    (``(c)`` is ``c`` in C++ as in the condition language)."""
    text = " ".join(text.split())
    while text.startswith("(") and text.endswith(")") and _balanced(text[1:-1]):
        text = text[1:-1].strip()
    return text


def _balanced(text: str) -> bool:
    depth = 0
    for c in text:
        depth += (c == "(") - (c == ")")
        if depth < 0:
            return False
    return depth == 0


def expression_key(text: str, lang: str | None = None):
    if lang is not None:
        return ("raw", lang, raw_key(text))
    try:
        return ("tree", parse_condition(text))
    except ConditionError:
        return ("text", " ".join(text.split()))


def literal_key(text: str):
    try:
        value = parse_literal(text)
    except Exception:  # not a literal: compare the text
        return ("text", text.strip())
    return (type(value).__name__, value)


def state_key(state: State) -> tuple:
    return (
        state.id, state.initial, state.src, state.end,
        tuple((p.name, literal_key(p.expr)) for p in state.overrides),
        tuple((a.id, tuple((p.name, expression_key(p.expr)) for p in a.params))
              for a in state.actions),
        tuple((t.id, t.target, t.lang, expression_key(t.cond, t.lang))
              for t in state.transitions),
        tuple(state_key(c) for c in state.children),
    )


def design_key(machine: Machine) -> tuple:
    return (
        machine.name, machine.initial, machine.platform, machine.step_order,
        tuple((c.id, literal_key(c.expr)) for c in machine.constants),
        tuple(state_key(s) for s in machine.states),
    )
