"""The Problems panel on a design of 1,000 states and about 1,500 findings: the rows a user
sees, their order, a click on a row far down the list, the tooltip, and the rows after an edit.

The guards are two texts only, so most states' chains have the same guard texts and the guard
analysis proves a few dozen distinct chains (it caches them by text): the design is big for
the panel, cheap for the solver."""

from __future__ import annotations

import os
import random
from pathlib import Path

import pytest
from PySide6.QtCore import QEvent, Qt
from PySide6.QtGui import QHelpEvent
from PySide6.QtWidgets import QApplication, QToolTip

from fsc.analysis import check
from fsc.designer.document import Document
from fsc.designer.problems_panel import DIAGNOSTIC_ROLE, ProblemsPanel
from fsc.diagnostics import Diagnostic
from fsc.io.fsc_format import save_fsc
from helpers.machines import random_machine
from helpers.panels import click_index

SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))
RANK = {"error": 0, "warning": 1, "note": 2}


def big_design():
    return random_machine(random.Random(3), n_states=1000,
                          condition=lambda rng: rng.choice(("robot.b0", "!robot.b1")))


@pytest.fixture
def panel(qtbot, tmp_path):
    path = tmp_path / "big.fsc"
    save_fsc(big_design(), path)
    doc = Document.open(path)  # the findings carry their lines in the file
    doc.set_condition("T0", "robot.b0 &&")  # an error, the first row
    panel = ProblemsPanel(doc)
    qtbot.addWidget(panel)
    panel.resize(1000, 320)
    panel.show()
    qtbot.waitExposed(panel)
    qtbot.waitUntil(lambda: panel.model.rowCount() > 1000, timeout=30_000)
    return panel


def rows(panel) -> list[tuple[str, ...]]:
    model = panel.model
    return [tuple(model.index(r, c).data() for c in range(model.columnCount()))
            for r in range(model.rowCount())]


def expected_rows(found: list[Diagnostic]) -> list[tuple[str, str, str, str]]:
    def where(d: Diagnostic) -> str:
        return "" if d.line is None else f"{d.line}" + (
            f":{d.column}" if d.column is not None else "")
    ordered = sorted(found, key=lambda d: (RANK[str(d.severity)], d.line or 0, d.column or 0))
    return [(str(d.severity), d.element or "", where(d), d.message) for d in ordered]


def test_every_finding_is_a_row_errors_first_then_warnings_then_notes(panel):
    doc = panel.document
    shown = rows(panel)
    assert sorted(shown) == sorted(expected_rows(check(doc.machine, file=str(doc.path))))
    assert len(shown) > 1400
    severities = [r[0] for r in shown]
    assert shown[0][:3] == ("error", "T0", shown[0][2]) and "note" in severities
    ranks = [(RANK[r[0]], *(int(n) for n in r[2].split(":"))) for r in shown]
    assert ranks == sorted(ranks)  # each severity in the file's order
    counts = {s: severities.count(s) for s in RANK}
    assert panel.summary.text() == (f"{counts['error']} error, {counts['warning']} warnings, "
                                    f"{counts['note']} notes")
    # a severity's icon shows in its first column; the three are different pictures
    model = panel.model
    pictures = []
    for r in (0, severities.index("warning"), severities.index("note")):
        icon = model.index(r, 0).data(Qt.ItemDataRole.DecorationRole)
        assert icon is not None and not icon.isNull()
        pictures.append(icon.pixmap(16, 16).toImage())
    assert pictures[0] != pictures[1] != pictures[2] != pictures[0]
    # the rows are read-only
    assert not model.flags(model.index(0, 3)) & Qt.ItemFlag.ItemIsEditable


def test_a_click_on_a_row_far_down_selects_its_transitions(panel, qtbot):
    model = panel.model
    shadowed = [r for r in range(model.rowCount())
                if model.index(r, 0).data(DIAGNOSTIC_ROLE).code == "shadowed-transition"]
    row = shadowed[-1]  # far below what the view shows at first
    assert row > 500
    finding = model.index(row, 0).data(DIAGNOSTIC_ROLE)
    with qtbot.waitSignal(panel.diagnosticActivated) as activated:
        click_index(qtbot, panel.view, model.index(row, 1))
    assert activated.args[0] is finding
    assert panel.document.selected_ids() == [finding.element, *finding.related]
    assert panel.details.isVisible() and panel.details.text().startswith("Taken instead: ")
    # the details line took room from the list: the clicked row stays in view
    viewport = panel.view.viewport()
    qtbot.waitUntil(lambda: viewport.rect().contains(
        panel.view.visualRect(model.index(row, 1))), timeout=2000)
    SHOTS.mkdir(parents=True, exist_ok=True)
    panel.grab().save(str(SHOTS / "problems-big-design.png"))
    # a state's row selects the state
    unreachable = next(r for r in range(model.rowCount())
                       if model.index(r, 0).data(DIAGNOSTIC_ROLE).code == "unreachable-state")
    click_index(qtbot, panel.view, model.index(unreachable, 3))
    assert panel.document.selected_ids() == [model.index(unreachable, 1).data()]


def test_the_message_tooltip_is_the_whole_diagnostic(panel, qtbot):
    model, view = panel.model, panel.view
    row = model.rowCount() // 2
    index = model.index(row, 3)
    view.scrollTo(index)
    centre = view.visualRect(index).center()
    QApplication.sendEvent(view.viewport(), QHelpEvent(
        QEvent.Type.ToolTip, centre, view.viewport().mapToGlobal(centre)))
    finding = index.data(DIAGNOSTIC_ROLE)
    qtbot.waitUntil(QToolTip.isVisible, timeout=2000)
    assert QToolTip.text() == finding.format()
    assert finding.message in QToolTip.text()
    QToolTip.hideText()
    # no tooltip on the other columns (the message is the one cut short)
    assert model.index(row, 1).data(Qt.ItemDataRole.ToolTipRole) is None


def test_after_a_drop_into_a_composite_the_rows_are_a_fresh_checks(panel, qtbot):
    doc = panel.document
    machine = doc.machine
    plain = [s.id for s in machine.states if not s.children][:5]
    into = "S9"  # a composite whose transitions change some 30 findings of the five
    assert machine.state(into).children
    before = rows(panel)
    doc.move_states({}, parents=dict.fromkeys(plain, into))
    assert all(machine.parent_of(s).id == into for s in plain)
    qtbot.waitUntil(lambda: rows(panel) != before, timeout=5000)
    fresh = check(machine, file=str(doc.path))  # the solver's whole answer, no time budget
    assert sorted(rows(panel)) == sorted(expected_rows(fresh))
    doc.undo_stack.undo()
    qtbot.waitUntil(lambda: rows(panel) == before, timeout=5000)
