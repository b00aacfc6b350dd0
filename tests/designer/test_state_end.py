"""Marking a state as a target or aborted end of its design in the property browser: one
undoable edit, saved as fsc:end, and read by the composite's state.done at once."""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import Qt

from fsc.designer.document import Document
from fsc.designer.property_browser import PropertyBrowser
from fsc.io.fsc_format import read_fsc

ENDS = Path(__file__).parents[1] / "data" / "ends"
SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))


def test_a_state_is_marked_from_the_property_browser(qapp, qtbot, tmp_path):
    doc = Document.open(ENDS / "fetch.fsc")
    browser = PropertyBrowser(doc)
    qtbot.addWidget(browser)
    browser.resize(420, 700)
    doc.select(["Seek"])
    combo = browser.state_end
    assert combo.currentData() == "" and doc.undo_stack.count() == 0
    combo.setFocus()
    qtbot.keyClick(combo, Qt.Key.Key_Down)  # browsing the closed box is no edit
    assert doc.machine.state("Seek").end is None and doc.undo_stack.count() == 0
    qtbot.keyClick(combo, Qt.Key.Key_Return)
    assert doc.machine.state("Seek").end == "target" and doc.undo_stack.count() == 1
    SHOTS.mkdir(parents=True, exist_ok=True)
    browser.grab().save(str(SHOTS / "state-end-property.png"))
    doc.undo_stack.undo()
    assert doc.machine.state("Seek").end is None and combo.currentData() == ""
    doc.undo_stack.redo()
    assert combo.currentData() == "target"
    doc.select(["Carry"])  # the row shows each state's own marking
    assert combo.currentData() == "target"
    doc.select(["Fail"])
    assert combo.currentData() == "aborted"
    saved = tmp_path / "fetch.fsc"
    doc.save(saved)
    assert read_fsc(saved).machine.state("Seek").end == "target"
    assert b'id="Seek" x="150" y="150" fsc:end="target"' in saved.read_bytes()
