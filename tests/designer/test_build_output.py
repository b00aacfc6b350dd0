"""The Build pane can be read: a fixed-width font, long lines wrapped to the pane (or, with
Wrap lines off, scrolled sideways), error lines coloured; a click on an error line of the
output, as on a row of the list, selects its transition and opens the Code Editor there;
the list's columns fit what they hold."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QFontInfo, QKeySequence
from PySide6.QtTest import QTest

LONG = "x" * 300


def wait_done(qtbot, window, timeout=60_000):
    panel = window.panels["build"]
    qtbot.waitUntil(lambda: not panel.running and panel.result is not None, timeout=timeout)
    return panel.result


def test_design_errors_in_the_output_are_links_to_their_transition(qtbot, striker, tmp_path):
    striker.document.set_condition("BallKnownT", "robot.ballknown &&")
    QTest.keySequence(striker, QKeySequence("Ctrl+G"))
    result = wait_done(qtbot, striker)
    assert result.status == "design-errors"
    panel = striker.panels["build"]
    assert QFontInfo(panel.output.font()).fixedPitch()
    # the errors are in the list too now, naming their transition
    rows = panel.diagnostic_items()
    assert rows and rows[0].text(2) == "BallKnownT" and rows[0].text(1).startswith(
        "striker.fsc:")
    header = panel.errors.header()
    width = panel.errors.fontMetrics().horizontalAdvance(rows[0].text(1))
    assert header.sectionSize(1) >= width  # the location is not cut
    links = panel.linked_lines()
    (line_no, diagnostic), *_ = links.items()
    assert diagnostic.element == "BallKnownT"
    block = panel.output.document().findBlockByNumber(line_no)
    assert "striker.fsc:4:" in block.text() and ": error:" in block.text()
    striker.docks["build"].show()
    striker.docks["build"].raise_()
    panel.output.verticalScrollBar().setValue(0)
    striker.grab().save(str(tmp_path / "build_pane.png"))
    rect = panel.output.blockBoundingGeometry(block).translated(
        panel.output.contentOffset()).toRect()
    striker.document.select([])
    QTest.mouseClick(panel.output.viewport(), Qt.MouseButton.LeftButton,
                     Qt.KeyboardModifier.NoModifier, rect.center())
    assert striker.document.selected_ids() == ["BallKnownT"]
    assert len(striker.dialogs) == 1
    assert striker.dialogs[0].windowTitle() == "Condition of BallKnownT"
    # a line that reports nothing is no link: a click there does nothing
    panel.append_line("make: leaving directory")
    plain = panel.output.document().blockCount() - 1
    other = panel.output.blockBoundingGeometry(panel.output.document().findBlockByNumber(
        plain)).translated(panel.output.contentOffset()).toRect()
    QTest.mouseClick(panel.output.viewport(), Qt.MouseButton.LeftButton,
                     Qt.KeyboardModifier.NoModifier, other.center())
    assert len(striker.dialogs) == 1


def test_long_lines_wrap_to_the_pane_or_scroll_sideways(striker):
    panel = striker.panels["build"]
    striker.docks["build"].show()
    panel.append_line("g++ -c " + LONG)
    block = panel.output.document().lastBlock()
    assert panel.wrap.isChecked()
    assert block.layout().lineCount() > 1  # wrapped: read without scrolling
    assert panel.output.horizontalScrollBar().maximum() == 0
    panel.wrap.click()
    assert block.layout().lineCount() == 1
    assert panel.output.horizontalScrollBar().maximum() > 0
