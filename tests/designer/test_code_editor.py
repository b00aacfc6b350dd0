"""The Code Editor, typed into as a user would: errors marked and cleared, completion, OK."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QTextCharFormat
from PySide6.QtWidgets import QApplication, QDialogButtonBox, QMessageBox

from fsc.conditions import ConditionContext
from fsc.designer.code_editor import (
    COMPLETION_ROLE,
    CodeEditorDialog,
    ConditionEdit,
    edit_condition,
)
from fsc.designer.document import Document
from fsc.designer.property_browser import PropertyBrowser

EXAMPLES = Path(__file__).parents[2] / "examples"
CONTEXT = ConditionContext.typed(
    {"ballknown": "bool", "ball.distance": "float", "ball.angle": "float"},
    {"threshold": 0.3})


@pytest.fixture
def dialog(qtbot):
    widget = CodeEditorDialog("", context=CONTEXT)
    qtbot.addWidget(widget)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


def underlines(editor: ConditionEdit) -> list[tuple[int, int, str]]:
    """(start, end, colour) of each wavy underline the editor shows."""
    found = []
    for selection in editor.extraSelections():
        fmt = selection.format
        assert fmt.underlineStyle() == QTextCharFormat.UnderlineStyle.WaveUnderline
        found.append((selection.cursor.selectionStart(), selection.cursor.selectionEnd(),
                      fmt.underlineColor().name()))
    return found


def type_text(qtbot, editor, text: str) -> None:
    """Type ``text`` key by key, closing the completion popup as a user would with Escape."""
    for char in text:
        qtbot.keyClicks(editor, char)
        if editor.completer.popup().isVisible() and char == " ":
            qtbot.keyClick(editor.completer.popup(), Qt.Key.Key_Escape)


def test_error_is_underlined_with_its_message_then_cleared(dialog, qtbot):
    editor = dialog.editor
    type_text(qtbot, editor, "robot.ballknwn && robot.ball.distance < ")
    # unfinished: the dangling operator is underlined in red, the message says why
    assert underlines(editor) == [(38, 39, "#ff0000")]
    assert dialog.message.text().startswith("1:39: error: unexpected end of condition")
    # finish it: now the misspelt field is marked
    type_text(qtbot, editor, "threshold")
    assert underlines(editor) == [(0, 14, "#ff0000")]
    message = dialog.message.text()
    assert message.startswith("1:1: error: unknown robot field 'robot.ballknwn'")
    assert "did you mean 'robot.ballknown'?" in message
    # fix the misspelling by moving there and typing the missing letter
    cursor = editor.textCursor()
    cursor.setPosition(12)
    editor.setTextCursor(cursor)
    qtbot.keyClicks(editor, "o")
    if editor.completer.popup().isVisible():
        qtbot.keyClick(editor.completer.popup(), Qt.Key.Key_Escape)
    assert editor.toPlainText() == "robot.ballknown && robot.ball.distance < threshold"
    assert underlines(editor) == []
    assert dialog.message.text() == "No problems."


def test_syntax_error_position_on_a_second_line(dialog, qtbot):
    editor = dialog.editor
    editor.setPlainText("robot.ballknown &&\n  robot.ball.distance \u2264 1")
    [(start, end, _)] = underlines(editor)
    assert editor.toPlainText()[start:end] == "\u2264"
    assert dialog.message.text() == "2:23: error: unexpected character '\u2264'"


def test_completion_offers_fields_after_robot_dot(dialog, qtbot):
    editor = dialog.editor
    qtbot.keyClicks(editor, "robot.ba")
    popup = editor.completer.popup()
    assert popup.isVisible()
    offered = [editor.completion_model.item(r).text().split()[0]
               for r in range(editor.completion_model.rowCount())]
    assert offered == ["ball.angle", "ball.distance", "ballknown"]
    # Down to the second entry, Enter inserts it in place of what was typed after "robot."
    qtbot.keyClick(popup, Qt.Key.Key_Down)
    qtbot.keyClick(popup, Qt.Key.Key_Return)
    assert editor.toPlainText() == "robot.ball.distance"
    assert not popup.isVisible()
    # not bool yet: the checker says so
    assert "must be bool" in dialog.message.text()
    qtbot.keyClicks(editor, " < th")
    assert popup.isVisible()
    qtbot.keyClick(popup, Qt.Key.Key_Return)
    assert editor.toPlainText() == "robot.ball.distance < threshold"
    assert dialog.message.text() == "No problems."


def test_ctrl_space_offers_functions_and_constants(dialog, qtbot):
    editor = dialog.editor
    qtbot.keyClicks(editor, "1 < ")
    editor.completer.popup().hide()
    qtbot.keyClick(editor, Qt.Key.Key_Space, Qt.KeyboardModifier.ControlModifier)
    offered = [editor.completion_model.item(r).text().split()[0]
               for r in range(editor.completion_model.rowCount())]
    assert {"threshold", "abs", "min", "max", "robot"} <= set(offered)


def test_legacy_form_is_a_note_and_raw_code_a_warning(dialog, qtbot):
    editor = dialog.editor
    editor.setPlainText("if (robot.ballknown) return true;")
    assert underlines(editor) == []  # a note is said, not underlined
    assert "note: legacy C++ form" in dialog.message.text()
    editor.setPlainText("robot->ballknown()")
    assert "error" in dialog.message.text()
    dialog.lang_combo.setCurrentIndex(dialog.lang_combo.findData("cpp"))
    assert editor.lang() == "cpp"
    assert "warning: raw cpp code" in dialog.message.text()
    assert underlines(editor) == [(0, 18, "#d08000")]


def test_highlighter_colours_each_kind(dialog):
    editor = dialog.editor
    editor.setPlainText("robot.ball.distance < abs(threshold) && true")
    layout = editor.document().firstBlock().layout()
    colours = {}
    for fmt_range in layout.formats():
        text = editor.toPlainText()[fmt_range.start:fmt_range.start + fmt_range.length]
        colours[text] = fmt_range.format.foreground().color().name()
    formats = editor.highlighter.formats
    assert colours["robot.ball.distance"] == formats["field"].foreground().color().name()
    assert colours["abs"] == formats["function"].foreground().color().name()
    assert colours["threshold"] == formats["constant"].foreground().color().name()
    assert colours["true"] == formats["keyword"].foreground().color().name()
    assert colours["&&"] == formats["operator"].foreground().color().name()


def test_ok_sets_the_condition_through_the_document(doc, qtbot):
    doc.select(["CloseT"])
    browser = PropertyBrowser(doc)
    qtbot.addWidget(browser)
    before = copy.deepcopy(doc.machine)

    def retype(dialog: CodeEditorDialog) -> bool:
        assert dialog.condition() == "robot.ball.distance < 0.3"
        assert dialog.message.text() == "No problems."
        dialog.editor.selectAll()
        qtbot.keyClicks(dialog.editor, "robot.ball.distance < 0.5 && robot.ballknown")
        dialog.editor.completer.popup().hide()
        qtbot.keyClick(dialog.editor, Qt.Key.Key_Return, Qt.KeyboardModifier.ControlModifier)
        return dialog.result() == dialog.DialogCode.Accepted

    browser.exec_dialog = retype
    qtbot.mouseClick(browser.edit_condition_button, Qt.MouseButton.LeftButton)
    assert doc.machine.transition("CloseT")[1].cond == \
        "robot.ball.distance < 0.5 && robot.ballknown"
    assert browser.transition_condition.text() == "robot.ball.distance < 0.5 && robot.ballknown"
    assert doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert doc.machine == before
    assert browser.transition_condition.text() == "robot.ball.distance < 0.3"


def test_cancel_or_unchanged_pushes_nothing(doc, qtbot):
    assert not edit_condition(doc, "CloseT", exec_dialog=lambda d: d.reject() or False)
    assert not edit_condition(doc, "CloseT", exec_dialog=lambda d: True)  # OK, unchanged
    assert doc.undo_stack.count() == 0


def test_escape_after_typing_asks_and_no_keeps_editing(doc, qtbot):
    asked = []

    def type_then_escape(dialog: CodeEditorDialog) -> bool:
        dialog.show()
        qtbot.waitExposed(dialog)
        qtbot.keyClicks(dialog.editor, " && robot.ballknown")
        dialog.editor.completer.popup().hide()
        dialog.ask_discard = lambda: asked.append(dialog.condition()) or False  # "No"
        qtbot.keyClick(dialog.editor, Qt.Key.Key_Escape)
        assert dialog.isVisible()  # still editing, nothing lost
        assert dialog.condition() == "robot.ball.distance < 0.3 && robot.ballknown"
        qtbot.mouseClick(dialog.buttons.button(QDialogButtonBox.StandardButton.Cancel),
                         Qt.MouseButton.LeftButton)
        assert dialog.isVisible() and len(asked) == 2
        dialog.ask_discard = lambda: asked.append(dialog.condition()) or True  # "Yes"
        qtbot.keyClick(dialog.editor, Qt.Key.Key_Escape)
        assert not dialog.isVisible()
        return dialog.result() == dialog.DialogCode.Accepted

    assert not edit_condition(doc, "CloseT", exec_dialog=type_then_escape)
    assert asked == ["robot.ball.distance < 0.3 && robot.ballknown"] * 3
    assert doc.machine.transition("CloseT")[1].cond == "robot.ball.distance < 0.3"
    assert doc.undo_stack.count() == 0


def test_escape_without_changes_closes_without_asking(doc, qtbot):
    def escape(dialog: CodeEditorDialog) -> bool:
        dialog.show()
        qtbot.waitExposed(dialog)
        dialog.ask_discard = lambda: pytest.fail("asked although nothing changed")
        qtbot.keyClicks(dialog.editor, "x")
        qtbot.keyClick(dialog.editor, Qt.Key.Key_Backspace)  # typed and taken back
        dialog.editor.completer.popup().hide()
        qtbot.keyClick(dialog.editor, Qt.Key.Key_Escape)
        return dialog.isVisible()

    assert not edit_condition(doc, "CloseT", exec_dialog=escape)
    assert doc.undo_stack.count() == 0


def test_the_discard_question_is_a_real_yes_no_box(qtbot):
    dialog = CodeEditorDialog("robot.ballknown", context=CONTEXT, title="Condition of T1")
    qtbot.addWidget(dialog)
    dialog.show()
    qtbot.waitExposed(dialog)
    qtbot.keyClicks(dialog.editor, " && false")
    dialog.editor.completer.popup().hide()
    seen = []

    def answer_no() -> None:
        box = QApplication.activeModalWidget()
        if not isinstance(box, QMessageBox):
            QTimer.singleShot(10, answer_no)
            return
        seen.append((box.windowTitle(), box.text()))
        box.button(QMessageBox.StandardButton.No).click()

    QTimer.singleShot(0, answer_no)
    qtbot.keyClick(dialog.editor, Qt.Key.Key_Escape)
    assert seen == [("Condition of T1", "Discard changes to the condition?")]
    assert dialog.isVisible() and dialog.condition() == "robot.ballknown && false"
    dialog.close()  # from code: closes without asking


def test_on_the_striker_example_with_its_soccer_platform(qapp, qtbot):
    doc = Document.open(EXAMPLES / "striker.fsc")
    assert doc.profile is not None and doc.profile.name == "soccer"

    def complete(dialog: CodeEditorDialog) -> bool:
        dialog.editor.selectAll()
        qtbot.keyClicks(dialog.editor, "robot.ba")
        offered = [dialog.editor.completion_model.item(r).data(COMPLETION_ROLE)
                   for r in range(dialog.editor.completion_model.rowCount())]
        assert "ball.distance" in offered and "ballknown" in offered
        assert "goal.distance" not in offered
        popup = dialog.editor.completer.popup()
        while popup.currentIndex().data(COMPLETION_ROLE) != "ball.distance":
            qtbot.keyClick(popup, Qt.Key.Key_Down)
        qtbot.keyClick(popup, Qt.Key.Key_Return)
        qtbot.keyClicks(dialog.editor, " < kick")  # a typo'd constant: marked at once
        assert "unknown name 'kick'" in dialog.message.text()
        qtbot.keyClicks(dialog.editor, "_angle")
        dialog.editor.completer.popup().hide()
        assert dialog.message.text() == "No problems."
        return True

    assert edit_condition(doc, "CloseEnoughT", exec_dialog=complete)
    assert doc.machine.transition("CloseEnoughT")[1].cond == "robot.ball.distance < kick_angle"
    doc.undo_stack.undo()
    assert doc.machine.transition("CloseEnoughT")[1].cond == "robot.ball.distance < threshold"


def test_positions_after_characters_outside_the_bmp(dialog, qtbot):
    # Qt counts UTF-16 units, Python code points: the mark must still cover the culprit
    editor = dialog.editor
    editor.setPlainText("\U0001f600 < 1")
    [(start, end, _)] = underlines(editor)
    cursor = editor.textCursor()
    cursor.setPosition(start)
    cursor.setPosition(end, cursor.MoveMode.KeepAnchor)
    assert cursor.selectedText() == "\U0001f600"
    editor.setPlainText("\U0001f600 < robot.ba")
    editor.moveCursor(editor.textCursor().MoveOperation.End)
    assert "ball.distance" in editor.update_completions(force=True)
    qtbot.keyClick(editor.completer.popup(), Qt.Key.Key_Down)
    qtbot.keyClick(editor.completer.popup(), Qt.Key.Key_Return)
    assert editor.toPlainText() == "\U0001f600 < robot.ball.distance"
