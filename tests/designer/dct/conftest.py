"""Fixtures of the design-code-test tests: a real main window (its own settings and recovery
folder) on a copy of the bundled striker example, so builds write only into tmp_path."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QMessageBox

from fsc.designer.mainwindow import MainWindow

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.fixture
def make_window(qtbot, tmp_path):
    def make(path: Path | None = None, size=(1400, 880)) -> MainWindow:
        settings = QSettings(str(tmp_path / "designer.ini"), QSettings.Format.IniFormat)
        window = MainWindow(settings=settings, recovery_dir=tmp_path / "recovery",
                            autosave_ms=3_600_000)
        # no modal dialog may block a test
        window.errors = []
        window.dialogs = []
        window.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
        window.show_error = window.errors.append
        window.exec_dialog = lambda dialog: window.dialogs.append(dialog) or False
        qtbot.addWidget(window)
        window.resize(*size)
        window.show()
        qtbot.waitExposed(window)
        window.activateWindow()  # shortcuts reach the active window only
        qtbot.waitUntil(window.isActiveWindow, timeout=5_000)
        if path is not None:
            assert window.open_file(path)
        return window

    return make


@pytest.fixture
def striker_file(tmp_path) -> Path:
    path = tmp_path / "striker.fsc"
    shutil.copy(EXAMPLES / "striker.fsc", path)
    return path


@pytest.fixture
def striker(make_window, striker_file) -> MainWindow:
    return make_window(striker_file)
