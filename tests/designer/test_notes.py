"""Notes on the canvas: added from the context menu or Edit > Add Note, the text typed in
place, moved and resized by dragging, deleted with Delete, each one undo step, saved in the
file and drawn again when it is opened."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from fsc.io.fsc_format import FSC_NS
from helpers.designer_ui import LEFT, NONE, choose, double_click, drag, right_click, vp

CTRL = Qt.KeyboardModifier.ControlModifier


def type_text(window, text: str) -> None:
    QTest.keyClicks(window.view.viewport(), text)


def note_centre(window, note_id):
    c = window.scene.notes.items[note_id].sceneBoundingRect().center()
    return c.x(), c.y()


def test_a_note_is_added_typed_moved_resized_and_deleted_with_undo(window, tmp_path):
    doc = window.document
    doc.add_state(0, 0, state_id="Search")
    doc.undo_stack.clear()
    choose(right_click(window, 300, 200), "Add Note Here")
    (note,) = doc.machine.notes
    assert (note.x, note.y) == (300, 200)
    assert window.scene.notes.editor is not None  # typed straight away
    type_text(window, "Turn in place:")
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_Return)  # a new line, not the end
    type_text(window, "the ball is usually in front")
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_Return, CTRL)
    assert window.scene.notes.editor is None
    assert note.text == "Turn in place:\nthe ball is usually in front"
    assert doc.undo_stack.count() == 2  # add, edit
    window.grab().save(str(tmp_path / "note.png"))
    # a drag moves it (snapped), one undo step
    start = note_centre(window, note.id)
    drag(window, start, (start[0] + 83, start[1] + 41))
    assert (note.x, note.y) == (380, 240)
    assert doc.undo_stack.count() == 3
    # its folded corner resizes it; the top-left corner stays
    box = window.scene.notes.items[note.id].sceneBoundingRect().adjusted(2, 2, -2, -2)
    left, top = box.left(), box.top()
    drag(window, (box.right() - 5, box.bottom() - 5), (box.right() + 95, box.bottom() + 35))
    assert (note.w, note.h) == (300, 120)
    assert (note.x - note.w / 2, note.y - note.h / 2) == (left, top)
    assert doc.undo_stack.count() == 4
    # double-click edits again; Escape gives up
    double_click(window, *note_centre(window, note.id))
    type_text(window, "scrap")
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_Escape)
    assert note.text.startswith("Turn in place") and doc.undo_stack.count() == 4
    # Delete takes the selected note away; undo brings it back
    QTest.mouseClick(window.view.viewport(), LEFT, NONE, vp(window, *note_centre(window,
                                                                                 note.id)))
    assert doc.selected_ids() == [note.id]
    window.actions["delete"].trigger()
    assert doc.machine.notes == [] and note.id not in window.scene.notes.items
    doc.undo_stack.undo()
    assert doc.machine.notes == [note] and note.id in window.scene.notes.items
    for _ in range(4):
        doc.undo_stack.undo()
    assert doc.machine.notes == [] and not window.scene.notes.items


def test_notes_are_saved_and_drawn_when_the_file_is_opened(make_window, tmp_path):
    window = make_window()
    doc = window.document
    doc.add_state(0, 0, state_id="Search")
    window.actions["add_note"].trigger()  # Edit > Add Note: where the user is looking
    type_text(window, "Ask the keeper first")
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_Return, CTRL)
    path = tmp_path / "noted.fsc"
    doc.save(path)
    text = path.read_text()
    assert f'xmlns:fsc="{FSC_NS}"' in text and ">Ask the keeper first</fsc:note>" in text
    again = make_window(path)
    (note,) = again.document.machine.notes
    assert note.text == "Ask the keeper first"
    item = again.scene.notes.items[note.id]
    assert item.isVisible() and item.sceneBoundingRect().center().x() == note.x
    assert again.scene.items_rect().contains(item.sceneBoundingRect())  # fit and export


def test_a_note_over_a_state_takes_the_press_not_the_state(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Under")
    note_id = doc.add_note(0, 0, "on top")
    drag(window, (0, 0), (100, 0))
    assert (doc.machine.state("Under").x, doc.machine.note(note_id).x) == (0, 100)


def test_presses_in_the_open_editor_are_the_editors_and_one_outside_keeps_the_text(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Search")
    note_id = doc.add_note(300, 200, "first")
    note = doc.machine.note(note_id)
    double_click(window, 300, 200)
    editor = window.scene.notes.editor
    assert editor is not None and editor.toPlainText() == "first"
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_End, CTRL)
    type_text(window, " line")
    # a click inside the editor places the cursor: the note does not move or close
    QTest.mouseClick(window.view.viewport(), LEFT, NONE, vp(window, 300, 200))
    assert window.scene.notes.editor is editor and (note.x, note.y) == (300, 200)
    # a click on the canvas elsewhere keeps what was typed, one undo step
    QTest.mouseClick(window.view.viewport(), LEFT, NONE, vp(window, -200, 300))
    assert window.scene.notes.editor is None
    assert note.text.startswith("first") and note.text != "first"
    doc.undo_stack.undo()
    assert note.text == "first"
