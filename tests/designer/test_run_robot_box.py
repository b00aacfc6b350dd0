"""The Run panel's Robot box applies a choice once made (arrow keys only browse)."""

from __future__ import annotations

from PySide6.QtTest import QTest


def test_arrow_keys_on_the_run_panels_robot_box_only_browse(window):
    from PySide6.QtCore import Qt

    panel = window.panels["run"]
    asked = []
    panel.ask_inputs_path = lambda: asked.append("dialog") or None
    box = panel.source_combo
    window.docks["run"].show()
    window.docks["run"].raise_()
    box.setFocus()
    QTest.keyClick(box, Qt.Key.Key_Down)  # onto "Recorded inputs (JSONL)…"
    assert box.currentData() != "manual" and asked == []
    QTest.keyClick(box, Qt.Key.Key_Escape)
    assert box.currentIndex() == 0 and asked == []
    QTest.keyClick(box, Qt.Key.Key_Down)
    QTest.keyClick(box, Qt.Key.Key_Return)  # a choice: now the file is asked for, once
    assert asked == ["dialog"]
    assert box.currentIndex() == 0  # no file chosen: back to the manual controls

