"""The Help menu: every keyboard shortcut of the window in one list, and the user guide."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QUrl
from PySide6.QtGui import QAction, QDesktopServices, QKeySequence
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QHeaderView,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
)

if TYPE_CHECKING:
    from fsc.designer.mainwindow import MainWindow

GUIDE = Path(__file__).resolve().parents[3] / "docs" / "guide.md"
"""The user guide in a source checkout."""
CANVAS_GESTURES = (
    ("Drag from a state's edge (or Shift+drag)", "Draw a transition"),
    ("Drag a state onto a composite state", "Nest it there (the container is highlighted)"),
    ("Double-click a state or a label", "Rename it"),
    ("Double-click an arrow", "Edit its condition"),
    ("Double-click a collapsed composite", "Open it again"),
    ("Double-click a note / drag its corner", "Edit its text / resize it"),
    ("Right-click", "What can be done there"),
    ("Wheel / Ctrl+wheel", "Scroll / zoom"),
    ("Middle button drag", "Pan"),
    ("Arrow keys (Shift: five steps)", "Move the selected states"),
)


def install(window: MainWindow) -> None:
    menu = window.menus["help"] = window.menuBar().addMenu("&Help")
    shortcuts = QAction("&Keyboard Shortcuts", window)
    shortcuts.setShortcut(QKeySequence(QKeySequence.StandardKey.HelpContents))
    shortcuts.triggered.connect(lambda checked=False: show_shortcuts(window))
    guide = QAction("User &Guide", window)
    guide.setStatusTip("Open the FSC Designer user guide")
    guide.triggered.connect(lambda checked=False: open_guide(window))
    window.actions["shortcuts"], window.actions["guide"] = shortcuts, guide
    menu.addActions([shortcuts, guide])


def open_guide(window: MainWindow) -> bool:
    """Open the guide in the desktop's viewer for Markdown (or say where it is)."""
    if not GUIDE.is_file():
        window.show_message("The user guide is docs/guide.md in the FSC Designer sources")
        return False
    return QDesktopServices.openUrl(QUrl.fromLocalFile(str(GUIDE)))


def shortcut_rows(window: MainWindow) -> list[tuple[str, str]]:
    """(command, keys) for every action of the window that has a shortcut, then the
    canvas's mouse gestures."""
    rows = []
    for action in window.actions.values():
        keys = ", ".join(k.toString(QKeySequence.SequenceFormat.NativeText)
                         for k in action.shortcuts())
        if keys:
            rows.append((action.text().replace("&", "").rstrip("…"), keys))
    return sorted(set(rows)) + list(CANVAS_GESTURES)


def show_shortcuts(window: MainWindow) -> QDialog:
    dialog = QDialog(window)
    dialog.setObjectName("shortcutsDialog")
    dialog.setWindowTitle("Keyboard shortcuts — FSC Designer")
    rows = shortcut_rows(window)
    table = QTableWidget(len(rows), 2, dialog)
    table.setHorizontalHeaderLabels(["Command", "Keys or gesture"])
    for row, (command, keys) in enumerate(rows):
        table.setItem(row, 0, QTableWidgetItem(command))
        table.setItem(row, 1, QTableWidgetItem(keys))
    table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
    table.verticalHeader().hide()
    table.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
    table.horizontalHeader().setStretchLastSection(True)
    buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close, dialog)
    buttons.rejected.connect(dialog.reject)
    layout = QVBoxLayout(dialog)
    layout.addWidget(table)
    layout.addWidget(buttons)
    dialog.resize(560, 520)
    dialog.show()
    return dialog
