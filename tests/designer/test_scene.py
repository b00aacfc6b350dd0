"""The canvas as a user drives it: toolbox drag-and-drop, drawing transitions, moving,
rubber-band selection, inline rename, delete, copy/paste, zoom; all undoable."""

from __future__ import annotations

import copy

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QDrag, QDragEnterEvent, QDragMoveEvent, QKeySequence
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from fsc.designer.items import GRID
from fsc.designer.scene import TOOL_MIME
from fsc.designer.toolbox import tool_mime_data
from helpers.designer_ui import click, double_click, drag, send_drop, state_centre, state_edge, vp

SHIFT = Qt.KeyboardModifier.ShiftModifier


def test_toolbox_state_button_starts_a_drag_with_the_state_tool(window, monkeypatch):
    seen = []

    def fake_exec(drag, *args):
        # QDrag.exec would block in a nested loop waiting for a real drop
        seen.append(bytes(drag.mimeData().data(TOOL_MIME)))
        return Qt.DropAction.CopyAction

    monkeypatch.setattr(QDrag, "exec", fake_exec)
    button = window.toolbox.state_button
    QTest.mousePress(button, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                     QPoint(10, 10))
    QTest.mouseMove(button, QPoint(10 + QApplication.startDragDistance() + 5, 14))
    QTest.mouseRelease(button, Qt.MouseButton.LeftButton)
    assert seen == [b"state"]
    assert window.document.machine.states == []  # the drop adds it; the release does not


def test_dropping_a_state_adds_it_snapped_and_undo_removes_it(window):
    doc = window.document
    send_drop(window, 123, 87, tool_mime_data("state"))
    assert [s.id for s in doc.machine.states] == ["State"]
    state = doc.machine.states[0]
    assert (state.x, state.y) == (120, 90)  # snapped to the grid
    assert doc.selected_ids() == ["State"]
    assert window.scene.state_items["State"].isSelected()
    send_drop(window, 400, 100, tool_mime_data("state"))
    assert [s.id for s in doc.machine.states] == ["State", "State1"]
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert doc.machine.states == [] and window.scene.state_items == {}


def test_dropping_a_state_on_a_state_nests_it(window):
    doc = window.document
    send_drop(window, 0, 0, tool_mime_data("state"))
    send_drop(window, 0, 0, tool_mime_data("state"))
    outer = doc.machine.state("State")
    assert [c.id for c in outer.children] == ["State1"]
    scene = window.scene
    # the container grew around its child
    assert scene.state_rect("State").contains(scene.state_rect("State1"))
    assert scene.state_items["State1"].zValue() > scene.state_items["State"].zValue()


def test_a_foreign_drag_is_refused(window):
    from PySide6.QtCore import QMimeData

    mime = QMimeData()
    mime.setText("hello")
    viewport = window.view.viewport()
    enter = QDragEnterEvent(QPointF(50, 50), Qt.DropAction.CopyAction, mime,
                            Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(viewport, enter)
    move = QDragMoveEvent(QPointF(50, 50), Qt.DropAction.CopyAction, mime,
                          Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(viewport, move)
    assert not move.isAccepted()
    assert window.document.machine.states == []


def two_states(window):
    doc = window.document
    doc.add_state(-150, 0, state_id="A")
    doc.add_state(150, 0, state_id="B")
    doc.undo_stack.clear()
    return doc


def test_drag_from_a_states_edge_to_another_draws_a_transition(window):
    doc = two_states(window)
    drag(window, state_edge(window, "A"), state_centre(window, "B"))
    source = doc.machine.state("A")
    assert [(t.id, t.target) for t in source.transitions] == [("T1", "B")]
    assert doc.machine.state("A").x == -150  # drawing did not move the state
    item = window.scene.transition_items["T1"]
    assert item.isSelected()
    assert item._label == "T1 (1)"
    doc.undo_stack.undo()
    assert doc.machine.state("A").transitions == []
    assert "T1" not in window.scene.transition_items


def test_transition_tool_click_source_then_target_and_self_loop(window):
    doc = two_states(window)
    window.toolbox.transition_button.click()
    assert window.scene.mode == "transition"
    click(window, *state_centre(window, "A"))
    assert doc.machine.state("A").transitions == []  # waiting for the target
    click(window, *state_centre(window, "B"), SHIFT)  # Shift on the target keeps the tool
    assert window.scene.mode == "transition"
    click(window, *state_centre(window, "B"))
    click(window, *state_centre(window, "B"))  # same state twice: a self-transition
    assert [(t.id, t.target) for t in doc.machine.state("A").transitions] == [("T1", "B")]
    assert [(t.id, t.target) for t in doc.machine.state("B").transitions] == [("T2", "B")]
    # one transition drawn without Shift: the pointer is back (as in Qt Creator and Groot)
    assert window.scene.mode == "select" and window.toolbox.pointer_button.isChecked()
    loop = window.scene.transition_items["T2"].path().boundingRect()
    b = window.scene.state_rect("B")
    assert loop.top() < b.top()  # drawn as a loop above the box
    # Escape cancels a half-drawn transition
    window.toolbox.transition_button.click()
    click(window, *state_centre(window, "A"))
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_Escape)
    click(window, *state_centre(window, "B"))
    assert len(doc.machine.state("A").transitions) == 1
    window.toolbox.pointer_button.click()
    assert window.scene.mode == "select"


def test_the_transition_tool_draws_one_drag_then_gives_the_pointer_back(window):
    doc = two_states(window)
    window.toolbox.transition_button.click()
    drag(window, state_centre(window, "A"), (0, 250))  # released on no state: tool kept
    assert doc.machine.state("A").transitions == [] and window.scene.mode == "transition"
    drag(window, state_centre(window, "A"), state_centre(window, "B"), modifiers=SHIFT)
    assert window.scene.mode == "transition"  # Shift: on to the next one
    drag(window, state_centre(window, "B"), state_centre(window, "A"))
    assert [t.target for t in doc.machine.state("A").transitions] == ["B"]
    assert [t.target for t in doc.machine.state("B").transitions] == ["A"]
    assert window.scene.mode == "select" and window.toolbox.pointer_button.isChecked()
    # with the pointer back, a press in a state's middle moves it, draws nothing
    before = doc.machine.state("A").x
    drag(window, state_centre(window, "A"), (state_centre(window, "A")[0] + 80,
                                             state_centre(window, "A")[1]))
    assert doc.machine.state("A").x > before
    assert len(doc.machine.state("A").transitions) == 1


def test_parallel_transitions_are_drawn_apart_with_priorities(window):
    doc = two_states(window)
    for _ in range(2):
        drag(window, state_edge(window, "A"), state_centre(window, "B"))
    drag(window, state_edge(window, "B"), state_centre(window, "A"))
    items = window.scene.transition_items
    mids = [items[t].path().pointAtPercent(0.5) for t in ("T1", "T2", "T3")]
    for i in range(3):
        for j in range(i + 1, 3):
            assert (mids[i] - mids[j]).manhattanLength() > 20
    assert [items[t]._label for t in ("T1", "T2", "T3")] == ["T1 (1)", "T2 (2)", "T3 (1)"]
    doc.move_transition("T2", 0)
    assert [items[t]._label for t in ("T1", "T2")] == ["T1 (2)", "T2 (1)"]


def test_moving_a_state_snaps_redraws_its_transitions_and_is_one_undo_step(window):
    doc = two_states(window)
    doc.add_transition("A", "B")
    doc.undo_stack.clear()
    arrow = window.scene.transition_items["T1"]
    before = arrow.path().pointAtPercent(1.0)
    drag(window, state_centre(window, "B"), (150 + 43, 0 + 67), steps=8)
    b = doc.machine.state("B")
    assert (b.x, b.y) == (190, 70)
    assert b.x % GRID == 0 and b.y % GRID == 0
    assert doc.undo_stack.count() == 1
    after = arrow.path().pointAtPercent(1.0)
    assert (after - before).manhattanLength() > 30  # the arrow follows
    assert window.scene.state_rect("B").center() == QPointF(190, 70)
    doc.undo_stack.undo()
    assert (doc.machine.state("B").x, doc.machine.state("B").y) == (150, 0)
    assert arrow.path().pointAtPercent(1.0) == before


def test_rubber_band_selects_several_and_they_move_together(window):
    doc = two_states(window)
    doc.add_state(0, 300, state_id="C")
    doc.undo_stack.clear()
    drag(window, (-300, -100), (300, 60))  # empty canvas to beyond A and B: rubber band
    assert sorted(doc.selected_ids()) == ["A", "B"]
    drag(window, state_centre(window, "A"), (-150 + 100, 0 + 50))
    assert (doc.machine.state("A").x, doc.machine.state("B").x) == (-50, 250)
    assert doc.machine.state("C").x == 0
    assert doc.undo_stack.count() == 1
    # Ctrl-click toggles one element in or out of the selection
    click(window, *state_centre(window, "C"), Qt.KeyboardModifier.ControlModifier)
    assert sorted(doc.selected_ids()) == ["A", "B", "C"]


def test_inline_rename_by_double_click_and_refusal(window):
    doc = two_states(window)
    scene = window.scene
    title = scene.state_items["A"].mapRectToScene(scene.state_items["A"].title_rect()).center()
    double_click(window, title.x(), title.y())
    assert scene.rename_editor is not None
    QTest.keyClicks(window.view.viewport(), "Searching")
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_Return)
    assert scene.rename_editor is None
    assert doc.kind_of("Searching") == "state" and doc.kind_of("A") is None
    assert "Searching" in scene.state_items and "A" not in scene.state_items
    # the renamed state stays selected, in the document and in the scene
    assert doc.selected_ids() == ["Searching"]
    assert scene.state_items["Searching"].isSelected()
    # a duplicate id is refused with a message and nothing changes; the typed text stays in
    # the editor to be corrected, and Escape gives up
    messages = []
    scene.message.connect(messages.append)
    editor = scene.start_rename("Searching")
    QTest.keyClicks(window.view.viewport(), "B")
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_Return)
    assert scene.rename_editor is editor and editor.text() == "B"
    assert doc.kind_of("Searching") == "state"
    assert messages and "already" in messages[-1]
    assert doc.undo_stack.count() == 1
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_Escape)
    assert editor.scene() is None and scene.rename_editor is None
    assert doc.kind_of("Searching") == "state" and doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert doc.kind_of("A") == "state"


def test_rename_a_transition_from_its_label(window):
    doc = two_states(window)
    doc.add_transition("A", "B")
    label = window.scene.transition_items["T1"].label_rect().center()
    double_click(window, label.x(), label.y())
    QTest.keyClicks(window.view.viewport(), "SeenT")
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_Return)
    assert doc.kind_of("SeenT") == "transition"
    assert window.scene.transition_items["SeenT"]._label == "SeenT (1)"


def test_double_click_on_an_arrow_asks_for_the_code_editor(window):
    doc = two_states(window)
    doc.add_transition("A", "B")
    opened = []
    window.scene.transitionActivated.disconnect()
    window.scene.transitionActivated.connect(opened.append)
    path = window.scene.transition_items["T1"].path()
    p = path.pointAtPercent(0.2)
    double_click(window, p.x(), p.y())
    assert opened == ["T1"]


def test_delete_key_removes_selection_and_undo_restores(window):
    doc = two_states(window)
    doc.add_transition("A", "B")
    doc.add_transition("B", "A")
    before = copy.deepcopy(doc.machine)
    click(window, *state_centre(window, "B"))
    assert doc.selected_ids() == ["B"]
    window.view.setFocus()
    QTest.keySequence(window, QKeySequence(QKeySequence.StandardKey.Delete))
    assert doc.kind_of("B") is None and doc.machine.state("A").transitions == []
    assert set(window.scene.transition_items) == set()
    window.actions["undo"].trigger()
    assert doc.machine == before
    assert set(window.scene.transition_items) == {"T1", "T2"}


def test_copy_paste_gives_fresh_ids_and_keeps_inner_transitions(window):
    doc = two_states(window)
    doc.add_transition("A", "B", "robot.x > 1")
    doc.add_action("A", "Kick")
    doc.add_state(0, 300, state_id="C")
    doc.add_transition("B", "C")
    doc.select(["A", "B"])
    window.actions["copy"].trigger()
    window.actions["paste"].trigger()
    new = doc.selected_ids()
    assert len(new) == 2 and not set(new) & {"A", "B", "C"}
    a2, b2 = (doc.machine.state(i) for i in new)
    # beside the originals, at the same height, overlapping none of them
    assert a2.y == 0 and a2.x > -150
    scene = window.scene
    for copied in new:
        for original in ("A", "B"):
            assert not scene.state_rect(copied).intersects(scene.state_rect(original))
    assert [a.id for a in a2.actions] == ["Kick"]
    # A->B came along as a copy between the copies; B->C (to a state not copied) did not
    assert [(t.target, t.cond) for t in a2.transitions] == [(b2.id, "robot.x > 1")]
    assert b2.transitions == []
    assert a2.transitions[0].id not in {t.id for t in doc.machine.state("A").transitions}
    window.actions["paste"].trigger()  # a second paste lands further along
    assert len(doc.machine.states) == 7
    window.actions["undo"].trigger()
    window.actions["undo"].trigger()
    assert [s.id for s in doc.machine.states] == ["A", "B", "C"]


def test_cut_removes_and_paste_brings_back(window):
    doc = two_states(window)
    doc.select(["B"])
    window.actions["cut"].trigger()
    assert doc.kind_of("B") is None
    window.actions["paste"].trigger()
    assert doc.kind_of("B") == "state"  # the id was free again
    assert (doc.machine.state("B").x, doc.machine.state("B").y) == (150, 0)  # back in place
    window.actions["paste"].trigger()  # a second paste: a copy beside it
    assert not window.scene.state_rect(doc.selected_ids()[0]).intersects(
        window.scene.state_rect("B"))


def test_zoom_by_wheel_and_shortcuts_and_fit(window):
    from PySide6.QtGui import QWheelEvent

    two_states(window)
    view = window.view
    z0 = view.zoom()
    centre = QPointF(view.viewport().rect().center())

    def wheel(modifiers):
        event = QWheelEvent(centre, QPointF(view.mapToGlobal(centre.toPoint())), QPoint(0, 0),
                            QPoint(0, -120), Qt.MouseButton.NoButton, modifiers,
                            Qt.ScrollPhase.NoScrollPhase, False)
        QApplication.sendEvent(view.viewport(), event)

    # the wheel scrolls (as in most editors and with a touchpad), Ctrl+wheel zooms
    top = view.verticalScrollBar().value()
    wheel(Qt.KeyboardModifier.NoModifier)
    assert view.zoom() == z0 and view.verticalScrollBar().value() > top
    wheel(Qt.KeyboardModifier.ControlModifier)
    assert view.zoom() == pytest.approx(z0 / 1.2)
    window.actions["zoom_in"].trigger()
    window.actions["zoom_in"].trigger()
    assert view.zoom() == pytest.approx(z0 * 1.2)
    window.actions["zoom_out"].trigger()
    window.actions["zoom_out"].trigger()
    assert view.zoom() == pytest.approx(z0 / 1.2)
    QTest.keySequence(window, QKeySequence(QKeySequence.StandardKey.ZoomIn))
    assert view.zoom() == pytest.approx(z0)
    window.document.move_states({"B": (2500, 1800)})
    window.actions["fit"].trigger()
    visible = view.mapToScene(view.viewport().rect()).boundingRect()
    assert visible.contains(window.scene.items_rect())


def test_initial_state_is_marked_and_follows_set_initial(window):
    doc = two_states(window)
    items = window.scene.state_items
    assert items["A"]._initial and not items["B"]._initial  # first state by default
    doc.set_initial("B")
    assert items["B"]._initial and not items["A"]._initial
    doc.undo_stack.undo()
    assert items["A"]._initial


def test_drag_into_a_container_nests_and_out_unnests_in_one_step(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Box")
    doc.add_state(0, 40, parent_id="Box", state_id="Inner")
    doc.resize_state("Box", 400, 300)
    doc.add_state(500, 0, state_id="Free")
    doc.undo_stack.clear()
    drag(window, state_centre(window, "Free"), (80, 60))
    assert doc.machine.parent_of("Free").id == "Box"
    assert doc.undo_stack.count() == 1
    # moving the container moves its children along
    drag(window, (0, -140), (100, -140))  # the title bar
    assert (doc.machine.state("Inner").x, doc.machine.state("Free").x) == (100, 180)
    drag(window, state_centre(window, "Free"), (700, 40))
    assert doc.machine.parent_of("Free") is None
    doc.undo_stack.undo()
    assert doc.machine.parent_of("Free").id == "Box"
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert doc.machine.parent_of("Free") is None
    assert (doc.machine.state("Free").x, doc.machine.state("Free").y) == (500, 0)


def test_resizing_a_container_by_its_corner(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Box")
    doc.add_state(0, 40, parent_id="Box", state_id="Inner")
    doc.resize_state("Box", 400, 300)
    doc.undo_stack.clear()
    r = window.scene.state_rect("Box")
    drag(window, (r.right() - 4, r.bottom() - 4), (r.right() + 46, r.bottom() + 26))
    box = doc.machine.state("Box")
    # the corner follows the pointer, the opposite corner stays, the child stays
    assert (box.w, box.h) == (450, 330)
    assert window.scene.state_rect("Box").topLeft() == r.topLeft()
    assert (doc.machine.state("Inner").x, doc.machine.state("Inner").y) == (0, 40)
    assert doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert (box.x, box.y, box.w, box.h) == (0, 0, 400, 300)
    # never smaller than its children need: they stay inside, under the title bar
    drag(window, (r.right() - 4, r.bottom() - 4), (r.left() + 20, r.top() + 20))
    inner = window.scene.state_rect("Inner")
    outer = window.scene.state_rect("Box")
    assert outer.contains(inner) and inner.top() >= outer.top() + 26


def test_select_all_and_find(window):
    doc = two_states(window)
    doc.add_transition("A", "B")
    window.actions["select_all"].trigger()
    assert sorted(doc.selected_ids()) == ["A", "B"]  # states: their arrows go along
    window.actions["find"].trigger()
    QTest.keyClicks(window.find_edit, "t1")
    QTest.keyClick(window.find_edit, Qt.Key.Key_Return)
    assert doc.selected_ids() == ["T1"]
    assert window.find("zzz") is None


def test_a_click_on_an_arrow_over_a_container_selects_the_arrow(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Box")
    doc.add_state(-100, 40, parent_id="Box", state_id="In1")
    doc.add_state(100, 40, parent_id="Box", state_id="In2")
    doc.resize_state("Box", 500, 300)
    doc.add_transition("In1", "In2")
    label = window.scene.transition_items["T1"].label_rect().center()
    click(window, label.x(), label.y())
    assert doc.selected_ids() == ["T1"]
    drag(window, (label.x(), label.y()), (label.x() + 50, label.y() + 50))
    assert (doc.machine.state("Box").x, doc.machine.state("Box").y) == (0, 0)  # not moved


def test_the_canvas_grows_to_hold_far_states(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Near")
    doc.add_state(9000, 7000, state_id="Far")
    assert window.scene.sceneRect().contains(window.scene.state_rect("Far"))
    doc.move_states({"Far": (-9000, -7000)})
    assert window.scene.sceneRect().contains(window.scene.state_rect("Far"))
    window.view.fit()
    visible = window.view.mapToScene(window.view.viewport().rect()).boundingRect()
    assert visible.contains(window.scene.state_rect("Far"))


def test_show_run_marks_the_active_chain_and_the_conditions(window):
    from PySide6.QtGui import QColor

    from fsc.designer.items import ACTIVE_FILL

    doc = two_states(window)
    doc.add_transition("A", "B", "robot.x > 1")
    doc.add_transition("A", "A", "robot.y")
    scene = window.scene
    scene.show_run(["A"], taken="T1", checked=[("T1", True)])
    assert scene.state_items["A"].run_mark == "active"
    assert scene.transition_items["T1"].run_mark == "taken"
    scene.show_run(["B"], checked=[("T2", False)])
    assert scene.state_items["A"].run_mark is None
    assert scene.transition_items["T2"].run_mark is False
    window.view.centerOn(state_centre(window, "B")[0], 0)
    image = window.view.viewport().grab().toImage()
    p = vp(window, *state_centre(window, "B"))
    assert QColor(image.pixel(p.x() + 30, p.y() + 10)) == ACTIVE_FILL  # painted, not just set
    scene.clear_run()
    assert scene.state_items["B"].run_mark is None


def test_arrow_keys_nudge_the_selection_as_one_undo_step(window):
    doc = two_states(window)
    doc.select(["A", "B"])
    window.view.setFocus()
    viewport = window.view.viewport()
    for _ in range(3):
        QTest.keyClick(viewport, Qt.Key.Key_Right)
    QTest.keyClick(viewport, Qt.Key.Key_Down, Qt.KeyboardModifier.ShiftModifier)
    a, b = doc.machine.state("A"), doc.machine.state("B")
    assert (a.x, a.y, b.x, b.y) == (-120, 50, 180, 50)
    assert doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert (a.x, a.y, b.x, b.y) == (-150, 0, 150, 0)


def test_a_transition_to_a_missing_state_is_drawn_as_a_stub(make_window, tmp_path):
    design = tmp_path / "dangling.fsc"
    design.write_text('<?xml version="1.0" encoding="UTF-8"?>\n'
                      '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">\n'
                      '  <state id="A" x="0" y="0">\n'
                      '    <transition id="Lost" event="" cond="" target="Nowhere"/>\n'
                      '  </state>\n</scxml>\n')
    window = make_window(design)
    item = window.scene.transition_items["Lost"]
    assert item._targetless and "does not exist" in item.toolTip()
    window.document.set_target("Lost", "A")
    assert not window.scene.transition_items["Lost"]._targetless
