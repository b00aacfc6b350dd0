"""Auto layout in the designer: of the whole design, of one composite state's children, or of
the selected sibling states, with progress and Cancel, applied as one undo step.

The layout itself is :func:`fsc.layout.auto_layout` (Qt-free); this module picks what to lay
out from the selection, shows :class:`~fsc.designer.progress.Progress` while it runs and
hands the boxes to :meth:`Document.set_boxes`. A collapsed composite is laid out as the
closed box the canvas draws it as; what it holds moves with it, as it is.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from fsc.designer.progress import Progress
from fsc.layout import HEADER, PADDING, Box, LayoutCancelled, auto_layout
from fsc.model import Machine, State

if TYPE_CHECKING:
    from fsc.designer.document import Document

Boxes = dict[str, tuple[float, float, float | None, float | None]]


def scope_of(machine: Machine, selected: list[str]) -> tuple[str, list[State] | None]:
    """What a layout of the selection lays out: (description, siblings) — one selected
    open composite: its children; two or more selected siblings: those; else the whole
    design (None). A collapsed composite counts as a plain state: its children are out of
    sight."""
    index = {s.id: s for s in machine.all_states()}
    states = [index[i] for i in selected if i in index]
    if len(states) == 1 and states[0].is_composite and not states[0].collapsed:
        return f"the states in {states[0].id}", states[0].children
    parents = {(p.id if (p := machine.parent_of(s.id)) else None) for s in states}
    if len(states) >= 2 and len(parents) == 1:
        return f"{len(states)} selected states", states
    return "the design", None


def closed_boxes(machine: Machine, scene) -> dict[str, Box]:
    """The collapsed composites of the design, each with the box ``scene`` draws it as."""
    boxes = {}
    for state in machine.all_states():
        if state.collapsed and state.children and scene.has_state(state.id):
            rect = scene.state_rect(state.id)
            boxes[state.id] = Box(rect.center().x(), rect.center().y(), rect.width(),
                                  rect.height())
    return boxes


def layout_boxes(machine: Machine, selected: list[str], progress=None,
                 closed: dict[str, Box] | None = None) -> tuple[str, Boxes]:
    """The boxes a layout of ``selected`` (see :func:`scope_of`) gives, for set_boxes.
    ``closed``: the collapsed composites, laid out as the boxes they are drawn as."""
    what, states = scope_of(machine, selected)
    found = auto_layout(machine, progress, states=states, closed=closed)
    boxes: Boxes = {}
    index = {s.id: s for s in machine.all_states()}
    # a collapsed composite and what it holds only move: their sizes stay as they are
    kept = {s.id for state_id in (closed or {}) for s in index[state_id].walk()}
    for state_id, box in found.items():
        state = index[state_id]
        if state_id in kept:
            boxes[state_id] = (box.x, box.y, state.w, state.h)
            continue
        composite = state.is_composite
        boxes[state_id] = (box.x, box.y, box.w if composite else None,
                           box.h if composite else None)
    if states is not None and len(selected) == 1 and index[selected[0]].is_composite:
        boxes[selected[0]] = _around(index[selected[0]], [found[s.id] for s in states])
    return what, boxes


def _around(composite: State, children: list[Box]) -> tuple[float, float, float, float]:
    """The composite's new box: its children's, with padding and room for the title."""
    left = min(b.x - b.w / 2 for b in children) - PADDING
    right = max(b.x + b.w / 2 for b in children) + PADDING
    top = min(b.y - b.h / 2 for b in children) - PADDING - HEADER
    bottom = max(b.y + b.h / 2 for b in children) + PADDING
    return (left + right) / 2, (top + bottom) / 2, right - left, bottom - top


def lay_out(document: Document, parent=None, selected: list[str] | None = None,
            message=None, scene=None) -> bool:
    """Lay out the selection (or the design) with progress; one undo step. Returns whether
    anything moved (False too when cancelled: nothing changed). ``scene``: where the
    collapsed composites are drawn (each is laid out as its closed box)."""
    say = message or (lambda text: None)
    machine = document.machine
    if not machine.states:
        say("Nothing to lay out")
        return False
    chosen = document.selected_ids() if selected is None else selected
    progress = Progress(parent, "Auto layout", "Laying out the states…")
    try:
        what, boxes = layout_boxes(machine, chosen, lambda d, t: progress.step(d, t),
                                   closed_boxes(machine, scene) if scene is not None else None)
    except LayoutCancelled:
        say("Auto layout cancelled: nothing moved")
        return False
    finally:
        progress.close()
    index = {s.id: s for s in machine.all_states()}
    if all((index[i].x, index[i].y, index[i].w, index[i].h) == b for i, b in boxes.items()):
        say("The layout is already the automatic one")
        return False
    document.set_boxes(boxes, "Auto layout" if what == "the design" else f"Lay out {what}")
    say(f"Laid out {what}: {len(boxes)} states (Undo puts them back)")
    return True
