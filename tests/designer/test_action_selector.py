"""The Action Selector, driven with keys and clicks: filter, add, reorder, remove, OK, undo."""

from __future__ import annotations

import copy
from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QDialog

from fsc.designer.action_selector import ActionSelectorDialog, edit_actions
from fsc.designer.document import Document
from fsc.designer.property_browser import PropertyBrowser

EXAMPLES = Path(__file__).parents[2] / "examples"
SOCCER = {
    "SearchObject": "Turn on the spot until the ball is seen",
    "GoToPose": "Walk to the target pose",
    "Kick": "Kick the ball forward",
    "Stand": "Stand still",
    "TurnLeft": "Turn left by a small angle",
}


def visible_actions(dialog) -> list[str]:
    proxy = dialog.proxy
    return [proxy.index(row, 0).data() for row in range(proxy.rowCount())]


def test_filter_matches_ids_and_descriptions(qtbot):
    dialog = ActionSelectorDialog(SOCCER, [])
    qtbot.addWidget(dialog)
    qtbot.keyClicks(dialog.filter_edit, "turn")
    # "TurnLeft" by id, "SearchObject" by its description
    assert visible_actions(dialog) == ["SearchObject", "TurnLeft"]
    dialog.filter_edit.clear()
    qtbot.keyClicks(dialog.filter_edit, "KICK")
    assert visible_actions(dialog) == ["Kick"]


def test_add_reorder_remove_with_keys_and_buttons(qtbot):
    dialog = ActionSelectorDialog(SOCCER, ["SearchObject"])
    qtbot.addWidget(dialog)
    dialog.show()
    # Enter in the filter box adds the only match and clears the filter
    qtbot.keyClicks(dialog.filter_edit, "kick")
    qtbot.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
    assert dialog.actions() == ["SearchObject", "Kick"]
    assert dialog.filter_edit.text() == ""
    # several matches: Enter says so and adds nothing
    qtbot.keyClicks(dialog.filter_edit, "o")
    qtbot.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
    assert dialog.actions() == ["SearchObject", "Kick"]
    assert "actions match" in dialog.message.text()
    dialog.filter_edit.clear()
    # pick a row of the platform list and press Enter there
    dialog.available_view.setFocus()
    dialog.available_view.setCurrentIndex(dialog.proxy.index(visible_actions(dialog).index(
        "Stand"), 0))
    qtbot.keyClick(dialog.available_view, Qt.Key.Key_Return)
    assert dialog.actions() == ["SearchObject", "Kick", "Stand"]
    # Ctrl+Up moves the current action up; the Down button moves it back down
    dialog.current_list.setFocus()
    dialog.current_list.setCurrentRow(2)
    qtbot.keySequence(dialog.current_list, QKeySequence("Ctrl+Up"))
    qtbot.keySequence(dialog.current_list, QKeySequence("Ctrl+Up"))
    assert dialog.actions() == ["Stand", "SearchObject", "Kick"]
    assert not dialog.up_button.isEnabled()  # already first
    qtbot.mouseClick(dialog.down_button, Qt.MouseButton.LeftButton)
    assert dialog.actions() == ["SearchObject", "Stand", "Kick"]
    # Delete removes the current one; the Remove button the next current one
    qtbot.keyClick(dialog.current_list, Qt.Key.Key_Delete)
    assert dialog.actions() == ["SearchObject", "Kick"]
    qtbot.mouseClick(dialog.remove_button, Qt.MouseButton.LeftButton)
    assert dialog.actions() == ["SearchObject"]


def test_unknown_and_invalid_ids_typed_in_the_filter(qtbot):
    dialog = ActionSelectorDialog(SOCCER, [])
    qtbot.addWidget(dialog)
    qtbot.keyClicks(dialog.filter_edit, "Dance")
    qtbot.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
    assert dialog.actions() == ["Dance"]
    # marked as not declared by the platform
    assert "not declared" in dialog.current_list.item(0).toolTip()
    qtbot.keyClicks(dialog.filter_edit, "no way")
    qtbot.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
    assert dialog.actions() == ["Dance"]
    assert "not a valid action id" in dialog.message.text()


def test_ok_from_the_property_browser_is_one_undoable_step(doc, qtbot):
    doc.select(["Search"])
    browser = PropertyBrowser(doc)
    qtbot.addWidget(browser)
    before = copy.deepcopy(doc.machine)

    def pick(dialog: ActionSelectorDialog) -> bool:
        # no platform: the actions the design already uses are offered
        assert visible_actions(dialog) == ["GoToPose", "Kick", "SearchObject"]
        qtbot.keyClicks(dialog.filter_edit, "goto")
        qtbot.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
        qtbot.keyClicks(dialog.filter_edit, "Celebrate")  # a new action, no platform to ask
        qtbot.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
        assert "not declared" not in dialog.current_list.item(2).toolTip()
        dialog.current_list.setCurrentRow(2)
        qtbot.mouseClick(dialog.up_button, Qt.MouseButton.LeftButton)
        qtbot.keyClicks(dialog.filter_edit, "kick")  # add Kick, then think better of it
        qtbot.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
        assert dialog.actions()[-1] == "Kick"
        qtbot.keyClick(dialog.current_list, Qt.Key.Key_Delete)
        qtbot.mouseClick(dialog.buttons.button(dialog.buttons.StandardButton.Ok),
                         Qt.MouseButton.LeftButton)
        return dialog.result() == QDialog.DialogCode.Accepted

    browser.exec_dialog = pick
    qtbot.mouseClick(browser.edit_actions_button, Qt.MouseButton.LeftButton)
    assert [a.id for a in doc.machine.state("Search").actions] == \
        ["SearchObject", "Celebrate", "GoToPose"]
    shown = [browser.state_actions.item(i).text() for i in range(browser.state_actions.count())]
    assert shown == ["SearchObject", "Celebrate", "GoToPose"]
    assert doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert doc.machine == before
    doc.undo_stack.redo()
    assert [a.id for a in doc.machine.state("Search").actions][1] == "Celebrate"


def test_cancel_changes_nothing(doc, qtbot):
    def cancel(dialog):
        qtbot.keyClick(dialog.current_list, Qt.Key.Key_Delete)
        dialog.reject()
        return False

    assert not edit_actions(doc, "Search", exec_dialog=cancel)
    assert [a.id for a in doc.machine.state("Search").actions] == ["SearchObject"]
    assert doc.undo_stack.count() == 0


def test_soccer_platform_actions_with_descriptions(qapp, qtbot):
    doc = Document.open(EXAMPLES / "striker.fsc")

    def pick(dialog: ActionSelectorDialog) -> bool:
        assert dialog.available_label.text() == "Actions of platform 'soccer':"
        assert set(visible_actions(dialog)) == set(doc.profile.actions)
        descriptions = {dialog.proxy.index(r, 0).data(): dialog.proxy.index(r, 1).data()
                        for r in range(dialog.proxy.rowCount())}
        assert descriptions["Kick"] == doc.profile.actions["Kick"].description
        qtbot.keyClicks(dialog.filter_edit, "goalkeeper")  # found by its description
        assert visible_actions(dialog) == ["Dive"]
        qtbot.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
        return True

    assert edit_actions(doc, "KickState", exec_dialog=pick)
    assert [a.id for a in doc.machine.state("KickState").actions] == ["Kick", "Dive"]
