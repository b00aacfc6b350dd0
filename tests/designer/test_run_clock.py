"""The Run panel and its trace table show SPEC section 8 as a run goes: each active state's
time and steps in state, the arguments each action got, and a design that reuses others runs
flattened (full ids). Driven through the real window's Step button."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import QSettings, Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QMessageBox

from fsc.designer.mainwindow import MainWindow

BEHAVIOUR = Path(__file__).parents[1] / "data" / "behaviour"
SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))


@pytest.fixture
def window(qtbot, tmp_path):
    def open_copy(*names: str) -> MainWindow:
        for name in names:
            shutil.copy(BEHAVIOUR / name, tmp_path / name)
        settings = QSettings(str(tmp_path / "designer.ini"), QSettings.Format.IniFormat)
        made = MainWindow(settings=settings, recovery_dir=tmp_path / "recovery",
                          autosave_ms=3_600_000)
        made.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
        qtbot.addWidget(made)
        made.resize(1400, 880)
        made.show()
        qtbot.waitExposed(made)
        assert made.open_file(tmp_path / names[0])
        return made

    return open_copy


def step(panel, n: int = 1) -> None:
    for _ in range(n):
        QApplication.processEvents()
        QTest.mouseClick(panel.step_button, Qt.MouseButton.LeftButton)


def cells(panel, row: int) -> list[str]:
    model = panel.timeline.model
    return [model.index(row, c).data() for c in range(model.columnCount())]


def test_each_active_states_time_and_steps_are_shown(window):
    w = window("ancestor_time.fsc")
    panel = w.panels["run"]
    w.docks["run"].raise_()
    step(panel, 3)
    assert panel.clock_label.text() == "In state: Play 0.02 s, 2 steps; Seek 0.02 s, 2 steps"
    assert cells(panel, 0)[:5] == [0, "Play / Seek", "Look", "", "Play 0.0 s / 0, Seek 0.0 s / 0"]
    assert cells(panel, 2)[4] == "Play 0.02 s / 2, Seek 0.02 s / 2"
    # scrubbing back shows that step's clock
    panel.timeline.show_step(1)
    assert panel.clock_label.text() == "In state: Play 0.01 s, 1 step; Seek 0.01 s, 1 step"
    SHOTS.mkdir(parents=True, exist_ok=True)
    w.grab().save(str(SHOTS / "run-clock.png"))


def test_the_actions_arguments_are_shown_with_their_values(window):
    w = window("params_declared.fsc", "clock.platform.toml")
    panel = w.panels["run"]
    panel.field_widgets["bx"].setValue(1.5)
    step(panel, 3)
    assert cells(panel, 0)[2] == "Walk(x=1.5, y=0.0, speed=1.0)"
    assert cells(panel, 2)[2:4] == ["Kick(power=3), Walk(x=0.0, y=0.0, speed=0.5)", "BackT"]
    assert panel.clock_label.text().splitlines() == [
        "In state: Hit 0.0 s, 0 steps",
        "Arguments: Kick(power=3), Walk(x=0.0, y=0.0, speed=0.5)"]


def test_a_design_that_reuses_others_runs_with_full_ids(window):
    w = window("include_twice.fsc", "getup.fsc")
    panel = w.panels["run"]
    step(panel, 2)
    assert panel.timeline.records[0].active == ("Fall1", "Fall1.Rise")
    assert "Fall1.Rise" in panel.clock_label.text()
