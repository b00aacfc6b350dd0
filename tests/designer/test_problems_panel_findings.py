"""The guard analysis in the designer: the Code Editor says, as the user types, what the solver
proves about the condition in its state; the Problems panel lists the findings, and a click on
one selects the transitions it names and shows its witness."""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDialogButtonBox

from fsc.designer.code_editor import CodeEditorDialog, edit_condition
from fsc.designer.document import Document
from fsc.designer.problems_panel import ProblemsPanel
from fsc.model import Machine, State, Transition
from helpers.panels import click_index, find_row

SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))


def guarded() -> Machine:
    return Machine(name="Guards", initial="A", states=[
        State("A", 100, 100, transitions=[
            Transition("Low", "B", "robot.x <= 1"),
            Transition("High", "B", "robot.x > 1 && !robot.seen"),
            Transition("Seen", "C", "robot.seen && robot.x < 0"),
        ]),
        State("B", 300, 100, transitions=[
            Transition("Near", "A", "robot.x < 0.5"),
            Transition("Flag", "A", "robot.seen"),
        ]),
        State("C", 300, 300),
    ])


def test_the_code_editor_proves_the_typed_condition_and_ok_updates_the_problems(qtbot):
    doc = Document(guarded())
    panel = ProblemsPanel(doc)
    qtbot.addWidget(panel)
    assert ("warning", "Seen") in [(d.severity, d.element) for d in panel.diagnostics()]
    shown: list[str] = []

    def type_a_fix(dialog: CodeEditorDialog) -> bool:
        qtbot.addWidget(dialog)
        dialog.show()
        qtbot.waitExposed(dialog)
        # the condition as it is: the solver says why it never fires
        qtbot.waitUntil(lambda: dialog.proof.isVisible(), timeout=3000)
        shown.append(dialog.proof.text())
        SHOTS.mkdir(parents=True, exist_ok=True)
        dialog.grab().save(str(SHOTS / "code-editor-shadowed.png"))
        # select all, type the fix: the proof line goes once the solver agrees
        qtbot.keyClick(dialog.editor, Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
        qtbot.keyClicks(dialog.editor, "robot.seen && robot.x > 2")
        dialog.editor.completer.popup().hide()
        qtbot.waitUntil(lambda: not dialog.proof.isVisible(), timeout=3000)
        qtbot.mouseClick(dialog.buttons.button(QDialogButtonBox.StandardButton.Ok),
                         Qt.MouseButton.LeftButton)
        return True

    assert edit_condition(doc, "Seen", exec_dialog=type_a_fix)
    assert shown == ["transition 'Seen' of state 'A' can never fire: whenever it is true, the "
                     "earlier transition 'Low' is taken first"]
    assert doc.machine.transition("Seen")[1].cond == "robot.seen && robot.x > 2"
    qtbot.waitUntil(lambda: "Seen" not in [d.element for d in panel.diagnostics()],
                    timeout=3000)
    # C is reachable now that Seen can fire
    assert "C" not in [d.element for d in panel.diagnostics()]


def test_the_code_editor_shows_an_overlap_as_it_is_typed(qtbot):
    doc = Document(guarded())
    seen: list[str] = []

    def type_an_overlap(dialog: CodeEditorDialog) -> bool:
        qtbot.addWidget(dialog)
        dialog.show()
        qtbot.waitExposed(dialog)
        qtbot.keyClick(dialog.editor, Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
        qtbot.keyClicks(dialog.editor, "robot.x > 0.25")
        dialog.editor.completer.popup().hide()
        qtbot.waitUntil(lambda: "both true" in dialog.proof.text(), timeout=3000)
        seen.append(dialog.proof.text())
        return False

    assert not edit_condition(doc, "Flag", exec_dialog=type_an_overlap)
    assert seen[0].startswith("transitions 'Near' and 'Flag' are both true when robot.x = ")
    assert doc.machine.transition("Flag")[1].cond == "robot.seen"  # cancelled: unchanged


def test_a_click_on_a_finding_selects_its_transitions_and_shows_the_witness(qtbot):
    doc = Document(guarded())
    panel = ProblemsPanel(doc)
    qtbot.addWidget(panel)
    panel.resize(900, 320)
    panel.show()
    qtbot.waitExposed(panel)
    assert not panel.details.isVisible()
    click_index(qtbot, panel.view, find_row(panel.model, "Flag", column=1))
    assert doc.selected_ids() == ["Flag", "Near"]
    assert panel.details.isVisible()
    text = panel.details.text()
    assert text.startswith("Witness: robot.seen = true, robot.x = ") and text.endswith(
        "; With: Near")
    SHOTS.mkdir(parents=True, exist_ok=True)
    panel.grab().save(str(SHOTS / "problems-witness.png"))
    click_index(qtbot, panel.view, find_row(panel.model, "Seen", column=1))
    assert doc.selected_ids() == ["Seen", "Low"]
    assert panel.details.text() == "Taken instead: Low"
