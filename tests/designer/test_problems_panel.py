"""The Problems panel: lists the checker's diagnostics, follows edits, a click selects."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtWidgets import QApplication

from fsc.designer.document import Document
from fsc.designer.problems_panel import ProblemsPanel, summary
from fsc.diagnostics import error, note, warning
from helpers.panels import click_index, find_row

FIGURE3 = Path(__file__).parents[1] / "data" / "figure3.fsc"


def rows(panel) -> list[tuple[str, ...]]:
    model = panel.model
    return [tuple(model.index(r, c).data() for c in range(model.columnCount()))
            for r in range(model.rowCount())]


def test_summary_counts():
    assert summary([]) == "No problems"
    assert summary([error("a"), warning("b"), warning("c")]) == "1 error, 2 warnings"
    assert summary([warning("b"), note("n")]) == "0 errors, 1 warning, 1 note"


def test_follows_edits_once_they_pause(doc, qtbot):
    panel = ProblemsPanel(doc)
    qtbot.addWidget(panel)
    # the guard analysis notes that CloseT and LostT can be true at once
    overlap = [("note", "LostT")]
    assert [r[:2] for r in rows(panel)] == overlap
    assert panel.summary.text() == "0 errors, 0 warnings, 1 note"
    doc.add_state(500, 500, state_id="Lonely")
    targetless = doc.add_transition("Lonely", None)
    assert [r[:2] for r in rows(panel)] == overlap  # not on every change: after a pause
    qtbot.waitUntil(lambda: len(rows(panel)) == 3, timeout=2000)
    assert {(r[0], r[1]) for r in rows(panel)} == {("warning", "Lonely"),
                                                  ("warning", targetless), *overlap}
    assert panel.summary.text() == "0 errors, 2 warnings, 1 note"
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    qtbot.waitUntil(lambda: [r[:2] for r in rows(panel)] == overlap, timeout=2000)


def test_click_selects_the_element(qapp, qtbot):
    doc = Document.open(FIGURE3)
    panel = ProblemsPanel(doc)
    qtbot.addWidget(panel)
    panel.resize(900, 300)
    panel.show()
    shown = rows(panel)
    # the file's repair and the checker's findings: warnings before notes, each in line order
    warnings = [(r[1], r[2]) for r in shown if r[0] == "warning"]
    assert {("BallKnownT", "4:5"), ("KickState", "7:3"), ("GoToBallState", "12:3"),
            ("", "13:74")} <= set(warnings)
    ranks = [({"error": 0, "warning": 1, "note": 2}[r[0]], int(r[2].split(":")[0]))
             for r in shown]
    assert ranks == sorted(ranks)
    with qtbot.waitSignal(panel.diagnosticActivated) as activated:
        click_index(qtbot, panel.view, find_row(panel.model, "GoToBallState", column=1))
    assert doc.selected_ids() == ["GoToBallState"]
    assert activated.args[0].code == "unreachable-state"
    click_index(qtbot, panel.view, find_row(panel.model, "BallKnownT", column=1))
    assert doc.selected_ids() == ["BallKnownT"]
    # a diagnostic about the file as a whole selects the machine
    click_index(qtbot, panel.view, panel.model.index(
        [(r[1], r[2]) for r in shown].index(("", "13:74")), 3))
    assert doc.selected_ids() == [""]
    QApplication.processEvents()


def test_errors_come_first(qapp, qtbot, doc):
    machine = doc.machine
    loaded = Document(machine, load_diagnostics=[
        warning("late warning", line=9), error("bad thing", line=20, element="Kick")])
    panel = ProblemsPanel(loaded)
    qtbot.addWidget(panel)
    assert [r[3] for r in rows(panel)][:2] == ["bad thing", "late warning"]
    assert panel.summary.text() == "1 error, 1 warning, 1 note"  # the note: an overlap
