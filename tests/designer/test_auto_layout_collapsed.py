"""Auto layout of a design with a collapsed composite: the composite is laid out as the
closed box the canvas draws, not as if it were open; what it holds moves with it and keeps
its places inside; one undo step puts everything back."""

from __future__ import annotations

from PySide6.QtCore import QRectF

from fsc.designer.items import TITLE_H
from fsc.layout import STATE_HEIGHT, V_GAP
from helpers.designer_ui import choose, right_click


def chain_through_a_box(doc) -> None:
    """First -> (In1 .. In2 inside Box, 500 x 400) -> Last, and a neighbour of Box."""
    doc.add_state(0, 0, state_id="Box")
    doc.add_state(-100, 20, parent_id="Box", state_id="In1")
    doc.add_state(120, 110, parent_id="Box", state_id="In2")
    doc.resize_state("Box", 500, 400)
    doc.add_state(900, -600, state_id="First")
    doc.add_state(-900, 700, state_id="Last")
    doc.add_state(-600, -300, state_id="Aside")
    doc.add_transition("First", "In1", "robot.b0")
    doc.add_transition("In1", "In2", "robot.b1")
    doc.add_transition("In2", "Last", "robot.b2")
    doc.add_transition("First", "Aside", "robot.b3")
    doc.undo_stack.clear()


def places_inside(doc) -> dict[str, tuple[float, float]]:
    box = doc.machine.state("Box")
    return {s.id: (s.x - box.x, s.y - box.y) for s in box.children}


def test_a_collapsed_composite_is_laid_out_as_its_closed_box(window, tmp_path):
    doc, scene = window.document, window.scene
    chain_through_a_box(doc)
    inside = places_inside(doc)
    open_rect = scene.state_rect("Box")
    choose(right_click(window, open_rect.center().x(), open_rect.top() + TITLE_H / 2),
           "Collapse")
    closed = QRectF(scene.state_rect("Box"))
    assert closed.height() < open_rect.height() / 2
    steps = doc.undo_stack.count()
    window.actions["auto_layout"].trigger()
    assert doc.undo_stack.count() == steps + 1
    box = scene.state_rect("Box")
    assert box.size() == closed.size() and doc.machine.state("Box").collapsed
    # the layers above and below are as near as if the closed box were a plain state (it is
    # smaller), not pushed away by the open container's 400 units
    first, last = scene.state_rect("First"), scene.state_rect("Last")
    assert box.center().y() - first.center().y() == STATE_HEIGHT + V_GAP
    assert last.center().y() - box.center().y() == STATE_HEIGHT + V_GAP
    shown = ["Box", "First", "Last", "Aside"]
    for i, a in enumerate(shown):
        for b in shown[i + 1:]:
            assert not scene.state_rect(a).intersects(scene.state_rect(b)), (a, b)
    # what it holds kept its places inside it, and its open size
    assert places_inside(doc) == inside
    assert (doc.machine.state("Box").w, doc.machine.state("Box").h) == (500, 400)
    window.view.fit()
    window.grab().save(str(tmp_path / "laid_out_collapsed.png"))
    # opened again: the children are where they were inside the container
    choose(right_click(window, box.center().x(), box.top() + TITLE_H / 2), "Expand")
    assert not doc.machine.state("Box").collapsed
    opened = scene.state_rect("Box")
    assert opened.center() == box.center() and opened.size() == open_rect.size()
    assert all(opened.contains(scene.state_rect(c)) for c in ("In1", "In2"))
    window.grab().save(str(tmp_path / "opened_again.png"))
    # one undo step for the layout: back where the states were
    doc.undo_stack.undo()  # the expand
    doc.undo_stack.undo()  # the layout
    assert scene.state_rect("Box") == closed and places_inside(doc) == inside
