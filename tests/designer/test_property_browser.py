"""The property browser, driven as a user would: type ids, pick targets, click priorities."""

from __future__ import annotations

import copy

import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtWidgets import QApplication, QLineEdit

from fsc.designer.property_browser import NO_TARGET, TOP_LEVEL, PropertyBrowser


@pytest.fixture
def browser(doc, qtbot):
    widget = PropertyBrowser(doc)
    qtbot.addWidget(widget)
    widget.show()
    return widget


def retype(qtbot, line_edit, text: str) -> None:
    line_edit.setFocus()
    line_edit.selectAll()
    qtbot.keyClicks(line_edit, text)
    qtbot.keyClick(line_edit, Qt.Key.Key_Return)


def test_the_form_follows_the_selection(doc, browser):
    assert browser.stack.currentWidget() is browser.machine_page
    assert browser.machine_name.text() == "Striker"
    doc.select(["GoTo"])
    assert browser.stack.currentWidget() is browser.state_page
    assert browser.state_id.text() == "GoTo"
    assert not browser.state_initial.isChecked()
    assert (browser.state_x.value(), browser.state_y.value()) == (300, 100)
    doc.select(["LostT"])
    assert browser.stack.currentWidget() is browser.transition_page
    assert browser.transition_source.text() == "GoTo"
    assert browser.transition_target.currentText() == "Search"
    assert browser.transition_condition.text() == "!robot.ballknown"
    assert browser.transition_priority.text() == "2 of 2"
    doc.select(["LostT", "Kick"])
    assert browser.stack.currentWidget() is browser.multi_page
    assert browser.title.text() == "2 elements selected"


@pytest.mark.parametrize(("new_id", "says"), [
    ("GoTo", "already used by a state"),
    ("LostT", "already used by a transition"),
    ("9lives", "not a valid identifier"),
    ("has space", "not a valid identifier"),
])
def test_refused_rename_says_why_and_changes_nothing(doc, browser, qtbot, new_id, says):
    doc.select(["Kick"])
    before = copy.deepcopy(doc.machine)
    retype(qtbot, browser.state_id, new_id)
    assert says in browser.message.text()
    assert doc.machine == before
    assert doc.undo_stack.count() == 0
    assert browser.state_id.text() == "Kick"  # the field is put back


def test_escape_puts_the_id_back(doc, browser, qtbot):
    doc.select(["Kick"])
    browser.state_id.setFocus()
    browser.state_id.selectAll()
    qtbot.keyClicks(browser.state_id, "Oops")
    qtbot.keyClick(browser.state_id, Qt.Key.Key_Escape)
    assert browser.state_id.text() == "Kick"
    browser.state_id.clearFocus()  # leaving the field now renames nothing
    assert doc.undo_stack.count() == 0


def test_rename_a_state_and_a_transition(doc, browser, qtbot):
    doc.select(["Kick"])
    retype(qtbot, browser.state_id, "KickBall")
    assert doc.machine.find_state("KickBall") is not None
    assert doc.machine.transition("CloseT")[1].target == "KickBall"  # transitions follow
    assert browser.title.text() == "State KickBall"
    assert browser.message.text() == ""
    doc.select(["CloseT"])
    retype(qtbot, browser.transition_id, "NearT")
    assert doc.machine.find_transition("NearT") is not None
    assert doc.undo_stack.count() == 2
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert doc.machine.find_state("Kick") is not None
    assert browser.stack.currentWidget() is browser.transition_page
    assert browser.transition_id.text() == "CloseT"  # the selection followed the undo


def test_reorder_priority_with_the_arrows(doc, browser, qtbot):
    doc.select(["LostT"])
    assert not browser.priority_down.isEnabled()
    qtbot.mouseClick(browser.priority_up, Qt.MouseButton.LeftButton)
    assert [t.id for t in doc.machine.state("GoTo").transitions] == ["LostT", "CloseT"]
    assert browser.transition_priority.text() == "1 of 2 (highest)"
    assert not browser.priority_up.isEnabled() and browser.priority_down.isEnabled()
    qtbot.mouseClick(browser.priority_down, Qt.MouseButton.LeftButton)
    assert [t.id for t in doc.machine.state("GoTo").transitions] == ["CloseT", "LostT"]
    doc.undo_stack.undo()
    assert [t.id for t in doc.machine.state("GoTo").transitions] == ["LostT", "CloseT"]
    assert browser.transition_priority.text() == "1 of 2 (highest)"


def test_target_is_a_choice_of_states(doc, browser, qtbot):
    doc.select(["DoneT"])
    combo = browser.transition_target
    choices = [combo.itemText(i) for i in range(combo.count())]
    assert choices == [NO_TARGET, "GoTo", "Kick", "Search"]
    combo.setFocus()
    # keyboard: choose "Kick" then the no-target entry
    combo.setCurrentIndex(combo.findText("Kick"))
    combo.activated.emit(combo.currentIndex())
    assert doc.machine.transition("DoneT")[1].target == "Kick"
    combo.setCurrentIndex(0)
    combo.activated.emit(0)
    assert doc.machine.transition("DoneT")[1].target is None
    assert doc.undo_stack.count() == 2
    doc.undo_stack.undo()
    assert combo.currentText() == "Kick"


def test_arrow_keys_on_a_closed_target_box_apply_only_on_enter(doc, browser, qtbot):
    doc.select(["DoneT"])
    combo = browser.transition_target
    start = combo.currentText()
    before = doc.machine.transition("DoneT")[1].target
    combo.setFocus()
    for _ in range(2):  # browsing: the box shows the entries passed, the design keeps its own
        qtbot.keyClick(combo, Qt.Key.Key_Up)
        assert not combo.view().isVisible()
        assert doc.machine.transition("DoneT")[1].target == before
    assert combo.currentText() != start and doc.undo_stack.count() == 0
    chosen = combo.currentData()
    qtbot.keyClick(combo, Qt.Key.Key_Return)
    assert doc.machine.transition("DoneT")[1].target == chosen
    assert doc.undo_stack.count() == 1  # one step for the one choice
    # Escape takes back what the keys passed, nothing applied
    qtbot.keyClick(combo, Qt.Key.Key_Down)
    assert combo.currentData() != chosen
    qtbot.keyClick(combo, Qt.Key.Key_Escape)
    assert combo.currentData() == chosen and doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert doc.machine.transition("DoneT")[1].target == before
    assert combo.currentText() == start


def test_browsing_the_parent_box_applies_once_when_focus_leaves(doc, browser, qtbot):
    outer = doc.add_state(800, 400, state_id="Outer")
    doc.add_state(820, 420, state_id="Inner", parent_id=outer)
    steps = doc.undo_stack.count()
    doc.select(["Kick"])
    combo = browser.state_parent
    assert combo.currentText() == TOP_LEVEL
    browser.activateWindow()
    qtbot.waitActive(browser)
    combo.setFocus()
    qtbot.waitUntil(combo.hasFocus)
    qtbot.keyClicks(combo, "I")  # typed letters browse too: "Inner", then on to "Outer"
    assert combo.currentText() == "Inner"
    qtbot.keyClick(combo, Qt.Key.Key_Down)
    assert combo.currentText() == "Outer"
    assert doc.machine.parent_of("Kick") is None and doc.undo_stack.count() == steps
    qtbot.keyClick(combo, Qt.Key.Key_Tab)  # on to the next field: the choice is made
    assert not combo.hasFocus()
    assert doc.machine.parent_of("Kick").id == "Outer"
    assert doc.undo_stack.count() == steps + 1


def test_initial_and_position(doc, browser, qtbot):
    doc.select(["GoTo"])
    box = browser.state_initial
    qtbot.mouseClick(box, Qt.MouseButton.LeftButton, pos=QPoint(8, box.height() // 2))
    assert doc.machine.initial_state.id == "GoTo"
    assert not browser.state_initial.isEnabled()  # the initial state stays initial
    browser.state_x.setFocus()
    browser.state_x.selectAll()
    qtbot.keyClicks(browser.state_x, "420")
    qtbot.keyClick(browser.state_x, Qt.Key.Key_Return)
    assert (doc.machine.state("GoTo").x, doc.machine.state("GoTo").y) == (420, 100)
    doc.undo_stack.undo()
    assert doc.machine.state("GoTo").x == 300
    assert browser.state_x.value() == 300


def edit_cell(qtbot, table, row: int, column: int, text: str) -> None:
    """Click a cell, F2 to edit it, type over its value and press Enter, as a user does."""
    table.scrollToItem(table.item(row, column))
    rect = table.visualItemRect(table.item(row, column))
    qtbot.mouseClick(table.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())
    qtbot.keyClick(table, Qt.Key.Key_F2)
    editor = QApplication.focusWidget()
    assert isinstance(editor, QLineEdit), "no cell editor opened"
    editor.selectAll()
    qtbot.keyClicks(editor, text)
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: table.state() != table.State.EditingState)  # commits queued


def test_machine_name_and_constants(doc, browser, qtbot):
    retype(qtbot, browser.machine_name, "Goalie")
    assert doc.machine.name == "Goalie"
    qtbot.mouseClick(browser.add_constant_button, Qt.MouseButton.LeftButton)
    assert [(c.id, c.expr) for c in doc.machine.constants] == [("constant1", "0")]
    # the new constant's id is open for editing: close that editor first
    qtbot.keyClick(QApplication.focusWidget(), Qt.Key.Key_Escape)
    table = browser.constants
    edit_cell(qtbot, table, 0, 1, "0.3")
    assert doc.machine.constants[0].expr == "0.3"
    edit_cell(qtbot, table, 0, 1, "far")
    assert "not a literal" in browser.message.text()
    assert doc.machine.constants[0].expr == "0.3"
    assert table.item(0, 1).text() == "0.3"
    edit_cell(qtbot, table, 0, 0, "threshold")
    assert [(c.id, c.expr) for c in doc.machine.constants] == [("threshold", "0.3")]
    count = doc.undo_stack.count()
    edit_cell(qtbot, table, 0, 0, "2far")
    assert "not a valid identifier" in browser.message.text()
    assert doc.undo_stack.count() == count
    table.setCurrentCell(0, 0)
    qtbot.mouseClick(browser.remove_constant_button, Qt.MouseButton.LeftButton)
    assert doc.machine.constants == []
    doc.undo_stack.undo()  # remove
    doc.undo_stack.undo()  # rename: one step
    assert [(c.id, c.expr) for c in doc.machine.constants] == [("constant1", "0.3")]
    assert browser.constants.item(0, 0).text() == "constant1"


def test_choosing_a_platform_loads_it(doc, browser, qtbot):
    assert "syntax only" in browser.platform_info.text()
    combo = browser.machine_platform
    assert [combo.itemText(i) for i in range(combo.count())] == ["", "empty", "soccer"]
    combo.setCurrentIndex(combo.findText("soccer"))
    combo.activated.emit(combo.currentIndex())
    assert doc.machine.platform == "soccer" and doc.profile.name == "soccer"
    assert browser.platform_info.text() == doc.profile.description
    # a path typed in that does not load: the design keeps it, the info line says so
    retype(qtbot, combo.lineEdit(), "nowhere.platform.toml")
    assert doc.machine.platform == "nowhere.platform.toml"
    assert "not loaded" in browser.platform_info.text()
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert doc.machine.platform is None and doc.profile is None
    assert combo.currentText() == ""


def test_arrow_keys_on_the_closed_platform_box_apply_one_choice(doc, browser, qtbot):
    combo = browser.machine_platform
    browser.activateWindow()
    qtbot.waitActive(browser)
    combo.setFocus()
    qtbot.waitUntil(combo.hasFocus)
    for shown in ("empty", "soccer"):  # browsing shows each profile, the design keeps none
        qtbot.keyClick(combo, Qt.Key.Key_Down)
        assert not combo.view().isVisible()
        assert combo.currentText() == shown
        assert doc.machine.platform is None and doc.undo_stack.count() == 0
    qtbot.keyClick(combo, Qt.Key.Key_Return)
    assert doc.machine.platform == "soccer" and doc.profile.name == "soccer"
    assert doc.undo_stack.count() == 1  # one step for the one choice
    # browsing back and leaving the box applies what it shows, once
    qtbot.keyClick(combo, Qt.Key.Key_Up)
    assert combo.currentText() == "empty" and doc.machine.platform == "soccer"
    qtbot.keyClick(combo, Qt.Key.Key_Tab)
    assert not combo.hasFocus()
    assert doc.machine.platform == "empty" and doc.undo_stack.count() == 2
    doc.undo_stack.undo()
    assert doc.machine.platform == "soccer" and combo.currentText() == "soccer"


def test_escape_on_the_platform_box_takes_back_the_browsed_profile(doc, browser, qtbot):
    combo = browser.machine_platform
    browser.activateWindow()
    qtbot.waitActive(browser)
    combo.setFocus()
    qtbot.waitUntil(combo.hasFocus)
    qtbot.keyClick(combo, Qt.Key.Key_Down)
    assert combo.currentText() == "empty"
    qtbot.keyClick(combo, Qt.Key.Key_Escape)
    assert combo.currentText() == ""
    qtbot.keyClick(combo, Qt.Key.Key_Tab)
    assert doc.machine.platform is None and doc.undo_stack.count() == 0


def test_a_typed_platform_path_applies_on_enter(doc, browser, qtbot):
    combo = browser.machine_platform
    combo.setFocus()
    combo.lineEdit().selectAll()
    qtbot.keyClicks(combo, "my.platform.toml")
    assert doc.machine.platform is None  # typing alone applies nothing
    qtbot.keyClick(combo, Qt.Key.Key_Return)
    assert doc.machine.platform == "my.platform.toml"
    assert doc.undo_stack.count() == 1
