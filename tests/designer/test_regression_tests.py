"""Save Run as Test and Run Tests in the designer: a run made with the manual controls is
saved as a test, passes as it is, and after an edit fails with its first differing step
marked on the Run panel's timeline. Driven through the real window and its Step button."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QDialog

from fsc.designer import regression_tests
from fsc.regression import read_test

DATA = Path(__file__).parents[1] / "data"
SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))


@pytest.fixture
def window(make_window, tmp_path):
    for name in ("linebot.fsc", "linebot.platform.toml"):
        shutil.copy(DATA / name, tmp_path / name)
    made = make_window(tmp_path / "linebot.fsc", size=(1400, 880))
    made.docks["run"].raise_()
    return made


def step(panel, n: int = 1) -> None:
    for _ in range(n):
        QApplication.processEvents()
        QTest.mouseClick(panel.step_button, Qt.MouseButton.LeftButton)


def manual_run(panel) -> None:
    """With the manual controls: follow the line, meet an obstacle, wait until it goes, lose
    the line."""
    line, sonar = panel.field_widgets["line.left"], panel.field_widgets["sonar.distance"]
    line.click()
    step(panel, 2)
    sonar.setValue(0.1)
    step(panel, 2)
    sonar.setValue(2.0)
    step(panel, 2)
    line.click()
    step(panel, 2)


def test_a_manual_run_saved_as_a_test_passes_then_fails_after_an_edit(window, tmp_path):
    panel = window.panels["run"]
    manual_run(panel)
    states = [r.state for r in panel.timeline.records]
    assert states == ["Follow", "Follow", "Follow", "Blocked", "Blocked", "Follow", "Follow",
                      "Search"]
    test_path = tmp_path / "linebot.tests" / "obstacle.jsonl"
    test_path.parent.mkdir()
    assert regression_tests.save_run_as_test(window, test_path) == test_path
    saved = read_test(test_path)
    assert saved.design == "LineFollower" and len(saved.steps) == 8
    assert saved.steps[2].inputs == {"sonar.distance": 0.1}

    [passed] = regression_tests.run_tests(window)
    assert passed.passed

    # the robot now stops only at 5 cm: the run differs where it met the obstacle
    window.document.set_condition("BlockedT", "robot.sonar.distance < 0.05")
    [failed] = regression_tests.run_tests(window)
    assert failed.status == "failed" and failed.step == 2
    timeline = panel.timeline
    assert timeline.source_label == "test obstacle"
    assert timeline.position == 2
    table = timeline.table.model()
    background = table.index(2, 0).data(Qt.ItemDataRole.BackgroundRole)
    assert isinstance(background, QBrush)
    assert table.index(2, 0).data(Qt.ItemDataRole.ToolTipRole) == \
        "step 2: transition: expected BlockedT, got none"
    assert table.index(1, 0).data(Qt.ItemDataRole.BackgroundRole) is None
    dialog = window.findChild(QDialog, "testResults")
    assert dialog is not None and dialog.isVisible()
    assert dialog.list.item(0).text().startswith("FAILED  obstacle: step 2:")
    SHOTS.mkdir(parents=True, exist_ok=True)
    window.grab().save(str(SHOTS / "test-failure-timeline.png"))
    dialog.grab().save(str(SHOTS / "test-results.png"))

    # a new run is not marked
    panel.reset_button.click()
    step(panel, 3)
    assert timeline.source_label == "run" and len(timeline.records) == 3
    assert timeline.table.model().index(2, 0).data(Qt.ItemDataRole.BackgroundRole) is None


def test_save_as_test_needs_a_run(window, tmp_path):
    assert regression_tests.save_run_as_test(window, tmp_path / "t.jsonl") is None
    assert "run the design first" in window.statusBar().currentMessage()


def test_run_tests_without_tests_says_how_to_make_one(window):
    assert regression_tests.run_tests(window) == []
    assert "Save Run as Test" in window.statusBar().currentMessage()


def test_the_design_menu_offers_the_three_actions(window):
    texts = [a.text() for a in window.menus["design"].actions()]
    assert {"Save Run as Te&st…", "Run &Tests", "Co&mpare With…"} <= set(texts)
