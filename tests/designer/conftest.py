"""Fixtures of the designer tests: real main windows with their own settings and recovery
folder (never the user's), answering every dialog that would block a test, and a small
striker design in a Document.

``make_window`` sizes the window and resets the view (canvas tests click at scene positions);
``make_run_window`` activates the window as the Run and Build panel tests need (shortcuts reach
the active window only) and records the dialogs it would have shown.
"""

from __future__ import annotations

import gc
import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QMessageBox

from fsc.designer.document import Document
from fsc.designer.mainwindow import MainWindow
from fsc.designer.threads import gui_thread_collects
from helpers.panels import striker as striker_machine

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"



@pytest.fixture(autouse=True)
def _collect_garbage_in_the_gui_thread(request):
    """No garbage collection starts outside the GUI thread during a designer test, and the
    garbage a test leaves (tests drop Documents and commands in reference cycles) is
    collected at its end, in the GUI thread. The designer's own threads never collect
    (fsc.designer.threads), but a test process has threads of its own: pytest-xdist's
    receiver thread allocates as messages come, so it may start a collection (seen in the
    controller process, not yet in a worker), which would destroy such Qt objects outside
    the GUI thread (a crash).
    A test module that watches the collector itself says ``AUTOMATIC_COLLECTION = True``."""
    if getattr(request.module, "AUTOMATIC_COLLECTION", False):
        yield
        gc.collect()
        return
    with gui_thread_collects():
        yield
        gc.collect()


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


@pytest.fixture
def make_run_window(qtbot, tmp_path):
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
    """A copy of the bundled striker example, so builds write only into tmp_path."""
    path = tmp_path / "striker.fsc"
    shutil.copy(EXAMPLES / "striker.fsc", path)
    return path


@pytest.fixture
def striker(make_run_window, striker_file) -> MainWindow:
    return make_run_window(striker_file)


@pytest.fixture
def doc(qapp):
    return Document(striker_machine())
