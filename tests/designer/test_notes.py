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


def state_and_note(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Search")
    note_id = doc.add_note(0, 140, "Remember the kickoff\nwhistle")
    doc.undo_stack.clear()
    return doc, note_id


def select_both(window, note_id) -> None:
    """A click on the state, a Ctrl+click on the note."""
    from helpers.designer_ui import click, state_centre

    click(window, *state_centre(window, "Search"))
    click(window, *note_centre(window, note_id), CTRL)


def test_notes_are_copied_cut_and_pasted_with_the_selection(window, tmp_path):
    doc, note_id = state_and_note(window)
    select_both(window, note_id)
    assert set(doc.selected_ids()) == {"Search", note_id}
    viewport = window.view.viewport()
    QTest.keyClick(viewport, Qt.Key.Key_C, CTRL)
    QTest.keyClick(viewport, Qt.Key.Key_V, CTRL)
    assert doc.undo_stack.count() == 1  # the state and the note: one paste
    pasted = doc.selected_ids()
    (copy,) = [n for n in doc.machine.notes if n.id in pasted]
    assert copy.id != note_id and copy.text == "Remember the kickoff\nwhistle"
    state = doc.machine.state(next(i for i in pasted if i != copy.id))
    # beside the originals, by one step for both
    original = doc.machine.note(note_id)
    assert (copy.x - original.x, copy.y - original.y) == (state.x - 0.0, state.y - 0.0)
    assert copy.x > original.x and copy.id in window.scene.notes.items
    assert window.scene.notes.items[copy.id].isSelected()
    window.grab().save(str(tmp_path / "pasted_note.png"))
    doc.undo_stack.undo()
    assert [n.id for n in doc.machine.notes] == [note_id]
    assert copy.id not in window.scene.notes.items
    # cut takes both away; a paste puts them back where they were, one undo step
    select_both(window, note_id)
    QTest.keyClick(viewport, Qt.Key.Key_X, CTRL)
    assert doc.machine.notes == [] and doc.machine.find_state("Search") is None
    QTest.keyClick(viewport, Qt.Key.Key_V, CTRL)
    (back,) = doc.machine.notes
    assert (back.x, back.y, back.text) == (0.0, 140.0, "Remember the kickoff\nwhistle")
    assert doc.machine.find_state("Search") is not None
    steps = doc.undo_stack.count()
    doc.undo_stack.undo()
    assert doc.machine.notes == [] and doc.undo_stack.count() == steps
    # a note alone is copied too
    doc.undo_stack.undo()  # the cut
    click_note = note_centre(window, note_id)
    QTest.mouseClick(viewport, LEFT, NONE, vp(window, *click_note))
    assert doc.selected_ids() == [note_id]
    assert window.copy() and len(window.paste()) == 1 and len(doc.machine.notes) == 2
    # and pasted where the context menu was opened
    choose(right_click(window, 400, -200), "Paste Here")
    assert len(doc.machine.notes) == 3 and (doc.machine.notes[-1].x,
                                            doc.machine.notes[-1].y) == (400, -200)


def test_notes_are_listed_in_the_object_browser_and_found_by_find(window, tmp_path):
    doc, note_id = state_and_note(window)
    browser = window.docks["object_browser"].widget()
    row = browser._items[note_id]
    assert row.text() == note_id
    assert row.index().siblingAtColumn(1).data() == "note: Remember the kickoff whistle"
    # the filter finds it by its text; a click on its row selects it on the canvas
    QTest.keyClicks(browser.filter_edit, "kickoff")
    index = browser.proxy.mapFromSource(row.index())
    assert index.isValid()
    rect = browser.view.visualRect(index)
    QTest.mouseClick(browser.view.viewport(), LEFT, NONE, rect.center())
    assert doc.selected_ids() == [note_id]
    assert window.scene.notes.items[note_id].isSelected()
    window.grab().save(str(tmp_path / "note_in_browser.png"))
    browser.filter_edit.clear()
    # the row follows the note's text, and goes with the note
    doc.set_note_text(note_id, "Kick off to the left")
    assert browser._items[note_id].index().siblingAtColumn(1).data() == \
        "note: Kick off to the left"
    # Find: the note's text matches, Enter selects it and brings it into view
    doc.select([])
    window.find_edit.setFocus()
    QTest.keyClicks(window.find_edit, "to the left")
    QTest.keyClick(window.find_edit, Qt.Key.Key_Return)
    assert doc.selected_ids() == [note_id]
    doc.remove_elements([note_id])
    assert note_id not in browser._items
