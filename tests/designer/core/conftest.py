"""Fixtures of the core designer tests: a main window with its own settings and recovery
folder (never the user's), and helpers that act on it as a user would (QTest mouse and keys
on the canvas's viewport)."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QMessageBox

from fsc.designer.mainwindow import MainWindow

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.fixture
def settings(tmp_path):
    return QSettings(str(tmp_path / "designer.ini"), QSettings.Format.IniFormat)


@pytest.fixture
def recovery_dir(tmp_path):
    return tmp_path / "recovery"


@pytest.fixture
def make_window(qtbot, settings, recovery_dir):

    def make(path: Path | None = None, size=(1200, 800), **kw) -> MainWindow:
        kw.setdefault("settings", settings)
        kw.setdefault("recovery_dir", recovery_dir)
        kw.setdefault("autosave_ms", 3_600_000)  # tests call autosave() themselves
        window = MainWindow(**kw)
        # no modal dialog may block a test: answers are recorded and given here
        window.errors = []
        window.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
        window.ask_restore = lambda recovery, *_: QMessageBox.StandardButton.No
        window.show_error = window.errors.append
        qtbot.addWidget(window)
        if size is not None:  # None: keep the size the settings restored
            window.resize(*size)
        window.show()
        qtbot.waitExposed(window)
        if path is not None:
            assert window.open_file(path)
        window.view.reset_zoom()
        window.view.centerOn(0, 0)
        return window

    return make


@pytest.fixture
def window(make_window):
    return make_window()


@pytest.fixture
def striker_window(make_window):
    return make_window(EXAMPLES / "striker.fsc")
