"""The window docks every panel of fsc.designer.panels.PANELS, each implementing the panel
interface; a panel that cannot be built stops the window instead of quietly missing."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QSettings, Qt

from fsc.designer import panels
from fsc.designer.document import Document
from fsc.designer.mainwindow import MainWindow
from fsc.designer.panels import PANELS, Panel, PanelSpec


def window(qtbot, tmp_path) -> MainWindow:
    settings = QSettings(str(tmp_path / "designer.ini"), QSettings.Format.IniFormat)
    made = MainWindow(settings=settings, recovery_dir=tmp_path / "recovery",
                      autosave_ms=3_600_000)
    qtbot.addWidget(made)
    return made


def test_every_panel_is_docked_and_follows_the_document(qtbot, tmp_path):
    w = window(qtbot, tmp_path)
    assert list(w.panels) == list(w.docks) == [spec.key for spec in PANELS]
    for spec in PANELS:
        assert isinstance(w.panels[spec.key], Panel), spec.key
        assert w.docks[spec.key].windowTitle() == spec.title
        assert w.dockWidgetArea(w.docks[spec.key]) == spec.area
        assert w.docks[spec.key].isHidden() is (not spec.shown), spec.key
        if spec.tabify_with:
            assert w.docks[spec.tabify_with] in w.tabifiedDockWidgets(w.docks[spec.key])
    other = Document()
    w._attach(other)
    assert all(getattr(p, "document", other) is other for p in w.panels.values())


def test_a_broken_panel_fails_the_window(qtbot, tmp_path, monkeypatch):
    def broken(window):
        raise RuntimeError("this panel is broken")

    spec = PanelSpec("broken", "Broken", Qt.DockWidgetArea.LeftDockWidgetArea, broken)
    monkeypatch.setattr("fsc.designer.mainwindow.PANELS", (*panels.PANELS, spec))
    with pytest.raises(RuntimeError, match="this panel is broken"):
        MainWindow(settings=QSettings(str(tmp_path / "d.ini"), QSettings.Format.IniFormat),
                   recovery_dir=tmp_path / "recovery", autosave_ms=3_600_000)


def test_a_new_panel_is_one_entry(qtbot, tmp_path, monkeypatch):
    from PySide6.QtWidgets import QLabel

    class Notes(QLabel):
        def set_document(self, document) -> None:
            self.setText(document.display_name())

    spec = PanelSpec("notes", "Notes", Qt.DockWidgetArea.RightDockWidgetArea,
                     lambda window: Notes(), tabify_with="run")
    monkeypatch.setattr("fsc.designer.mainwindow.PANELS", (*panels.PANELS, spec))
    w = window(qtbot, tmp_path)
    assert w.docks["notes"].widget() is w.panels["notes"]
    assert any(a.text() == "Notes" for a in w.menus["panels"].actions())
    w._attach(Document())
    assert w.panels["notes"].text() == "untitled.fsc"


def test_only_the_window_docks_and_only_from_the_list():
    """A dock made anywhere else would be a second way to assemble the window."""
    from pathlib import Path

    import fsc.designer

    folder = Path(fsc.designer.__file__).parent
    docking = sorted(p.name for p in folder.glob("*.py")
                     if "addDockWidget(" in p.read_text(encoding="utf-8")
                     or "QDockWidget(" in p.read_text(encoding="utf-8"))
    assert docking == ["mainwindow.py"]
