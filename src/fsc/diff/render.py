"""The words of a diff (text lines, JSON) and the outline of one design for ``git diff``.

:func:`outline` is what ``fsc diff --textconv FILE`` prints: the design as indented lines that
read like its behaviour (states, their actions, their transitions in priority order with their
conditions, constants), with positions on lines of their own, so a text diff of two outlines
shows what changed in words and a moved state shows as one changed ``at`` line.
"""

from __future__ import annotations

from fsc.diff.semantic import DesignDiff, action_text
from fsc.model import Machine, State


def diff_lines(diff: DesignDiff) -> list[str]:
    """One line per change (notes in parentheses), then the layout line; nothing when same."""
    lines = []
    for change in diff.changes:
        note = f" ({change.note})" if change.note else ""
        lines.append(change.message + note)
    if diff.layout:
        lines.append(("layout: " if lines else "layout only: ") + diff.layout.message)
    return lines


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else str(value)


def outline(machine: Machine) -> str:
    """The design as text, one fact a line, in document order (see the module)."""
    initial = machine.initial_state.id if machine.initial_state else "none"
    head = f"design {machine.name or '(unnamed)'}: platform {machine.platform or 'none'}, " \
           f"initial {initial}, step order {machine.step_order}"
    lines = [head]
    for c in machine.constants:
        lines.append(f"constant {c.id} = {c.expr}")

    def state(s: State, depth: int) -> None:
        pad = "  " * depth
        lines.append(f"{pad}state {s.id}")
        inner = pad + "  "
        if s.src is not None:
            overrides = ", ".join(f"{p.name}={p.expr}" for p in s.overrides)
            lines.append(f"{inner}reuses {s.src}" + (f" ({overrides})" if overrides else ""))
        if s.actions:
            lines.append(f"{inner}actions {', '.join(action_text(a) for a in s.actions)}")
        for i, t in enumerate(s.transitions, 1):
            cond = " ".join(t.cond.split()) or "always"
            lang = f" [{t.lang}]" if t.lang else ""
            lines.append(f"{inner}{i}. {t.id} -> {t.target or 'itself'} when {cond}{lang}")
        if s.children:
            first = s.initial_child
            lines.append(f"{inner}initial {first.id if first else 'none'}")
        size = f", size {_number(s.w)} x {_number(s.h)}" if s.w is not None and s.h is not None \
            else ""
        lines.append(f"{inner}at {_number(s.x)}, {_number(s.y)}{size}")
        for child in s.children:
            state(child, depth + 1)

    for s in machine.states:
        state(s, 0)
    return "\n".join(lines) + "\n"
