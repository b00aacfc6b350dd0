"""The Action Selector's arguments (SPEC section 8.2): a field per declared parameter with its
type, unit, range and default, checked as it is typed, completing names; free parameters
without a platform; OK applies actions and arguments as one undoable step; the property
browser and the state box show the arguments; the step order is a machine property."""

from __future__ import annotations

import copy
import os
from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDialog

from fsc.designer.action_selector import ActionSelectorDialog, edit_actions
from fsc.designer.document import Document
from fsc.designer.property_browser import PropertyBrowser
from fsc.model import Action, Param

BEHAVIOUR = Path(__file__).parents[1] / "data" / "behaviour"
SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))


def ok(qtbot, dialog) -> None:
    qtbot.mouseClick(dialog.buttons.button(dialog.buttons.StandardButton.Ok),
                     Qt.MouseButton.LeftButton)


def test_declared_parameters_are_typed_checked_as_typed_and_default_shown(qapp, qtbot,
                                                                          tmp_path):
    doc = Document.open(BEHAVIOUR / "params_declared.fsc")
    before = copy.deepcopy(doc.machine)

    def edit(dialog: ActionSelectorDialog) -> bool:
        dialog.current_list.setCurrentRow(0)  # Walk(speed=1, x=robot.bx)
        assert dialog.params_box.title() == "Arguments of Walk"
        assert list(dialog.param_edits) == ["x", "y", "speed"]  # the profile's order
        labels = [dialog.params_form.itemAt(r, dialog.params_form.ItemRole.LabelRole)
                  .widget().text() for r in range(dialog.params_form.rowCount())]
        assert labels == ["x (float, m, -4.5 to 4.5):", "y (float, m):",
                          "speed (float, m/s, 0.0 to 1.0):"]
        y, x, speed = (dialog.param_edits[n] for n in ("y", "x", "speed"))
        assert y.placeholderText() == "default 0.0" and y.toPlainText() == ""
        assert x.placeholderText() == "required"
        assert (x.toPlainText(), speed.toPlainText()) == ("robot.bx", "1")
        # typing a bool where a float goes is an error at once, named in the message line
        speed.selectAll()
        qtbot.keyClicks(speed, "robot.bx > 1")
        assert [i.message for i in speed.issues()] == ["the parameter is float, but this is "
                                                       "bool"]
        assert dialog.message.text().startswith("speed: the parameter is float")
        ok(qtbot, dialog)  # refused while a field has an error
        assert dialog.result() != QDialog.DialogCode.Accepted
        assert "Fix the argument first" in dialog.message.text()
        speed.selectAll()
        qtbot.keyClicks(speed, "state.ti")  # completion offers the state's clock
        assert "time" in speed.update_completions(force=True)
        speed.selectAll()
        qtbot.keyClicks(speed, "0.5 * state.time")
        assert speed.issues() == []
        qtbot.keyClicks(y, "robot.bx / 2")
        assert dialog.current_list.item(0).text() == \
            "Walk(speed=0.5 * state.time, x=robot.bx, y=robot.bx / 2)"
        dialog.resize(900, 560)
        SHOTS.mkdir(parents=True, exist_ok=True)
        dialog.grab().save(str(SHOTS / "action_arguments.png"))
        ok(qtbot, dialog)
        return dialog.result() == QDialog.DialogCode.Accepted

    assert edit_actions(doc, "Aim", exec_dialog=edit)
    assert doc.machine.state("Aim").actions == [Action("Walk", [
        Param("speed", "0.5 * state.time"), Param("x", "robot.bx"), Param("y", "robot.bx / 2")])]
    assert doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert doc.machine == before
    doc.undo_stack.redo()
    assert doc.machine.state("Aim").actions[0].param("y").expr == "robot.bx / 2"


def test_an_action_without_parameters_and_a_required_one_left_empty(qapp, qtbot):
    doc = Document.open(BEHAVIOUR / "params_declared.fsc")

    def edit(dialog: ActionSelectorDialog) -> bool:
        qtbot.keyClicks(dialog.filter_edit, "Wait")
        qtbot.keyClick(dialog.filter_edit, Qt.Key.Key_Return)
        assert dialog.current_list.currentItem().text() == "Wait"
        label = dialog.params_form.itemAt(0, dialog.params_form.ItemRole.SpanningRole)
        assert label.widget().text() == "Wait takes no parameters."
        dialog.current_list.setCurrentRow(0)
        dialog.param_edits["x"].clear()
        assert [i.message for i in dialog.param_edits["x"].issues()] == \
            ["the parameter has no value: write an expression"]
        return False

    assert not edit_actions(doc, "Aim", exec_dialog=edit)


def test_without_a_platform_any_parameter_is_given_by_name(doc, qtbot):
    def edit(dialog: ActionSelectorDialog) -> bool:
        dialog.current_list.setCurrentRow(0)  # SearchObject
        assert dialog.new_param_name is not None
        qtbot.keyClicks(dialog.new_param_name, "2fast")
        qtbot.keyClick(dialog.new_param_name, Qt.Key.Key_Return)
        assert "not a valid parameter name" in dialog.message.text()
        dialog.new_param_name.clear()
        qtbot.keyClicks(dialog.new_param_name, "sweep")
        qtbot.keyClick(dialog.new_param_name, Qt.Key.Key_Return)
        qtbot.keyClicks(dialog.param_edits["sweep"], "robot.ball.distance * 2")
        assert dialog.param_edits["sweep"].issues() == []
        ok(qtbot, dialog)
        return dialog.result() == QDialog.DialogCode.Accepted

    doc.select(["Search"])
    browser = PropertyBrowser(doc)
    qtbot.addWidget(browser)
    browser.exec_dialog = edit
    qtbot.mouseClick(browser.edit_actions_button, Qt.MouseButton.LeftButton)
    assert doc.machine.state("Search").actions == [
        Action("SearchObject", [Param("sweep", "robot.ball.distance * 2")])]
    assert browser.state_actions.item(0).text() == "SearchObject(sweep=robot.ball.distance * 2)"


def test_undoing_a_removal_gives_the_arguments_back(qapp):
    doc = Document.open(BEHAVIOUR / "params_declared.fsc")
    hit = copy.deepcopy(doc.machine.state("Hit").actions)
    doc.set_actions("Hit", ["Kick"])
    assert doc.machine.state("Hit").actions == [Action("Kick")]
    doc.undo_stack.undo()
    assert doc.machine.state("Hit").actions == hit


def test_the_step_order_is_a_machine_property(doc, qtbot):
    browser = PropertyBrowser(doc)
    qtbot.addWidget(browser)
    doc.select([])
    combo = browser.machine_order
    assert combo.currentData() == "act-decide"
    combo.setFocus()
    qtbot.keyClick(combo, Qt.Key.Key_Down)  # browsing the closed box is no edit
    assert doc.machine.order is None and doc.undo_stack.count() == 0
    qtbot.keyClick(combo, Qt.Key.Key_Return)
    assert doc.machine.order == "decide-act" and doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert doc.machine.order is None and combo.currentData() == "act-decide"
    doc.undo_stack.redo()
    assert combo.currentData() == "decide-act"
    qtbot.keyClick(combo, Qt.Key.Key_Up)
    qtbot.keyClick(combo, Qt.Key.Key_Return)
    assert doc.machine.order is None  # the default is not written into the file
