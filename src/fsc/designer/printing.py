"""File ▸ Print…: the diagram on a printed page (or a PDF, as the print dialog offers).

The whole diagram is scaled to fit the page, keeping its proportions, on a page turned to
its shape (landscape for a wide design); the selection is not printed, items draw
themselves as for an export (vectors, white behind).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QKeySequence, QPageLayout, QPainter
from PySide6.QtPrintSupport import QPrintDialog, QPrinter
from PySide6.QtWidgets import QDialog

if TYPE_CHECKING:
    from fsc.designer.mainwindow import MainWindow


def install(window: MainWindow) -> None:
    """File ▸ Print… with the platform's shortcut (Ctrl+P), after Export Image."""
    action = window._action("print", "&Print…", lambda: print_diagram(window),
                            QKeySequence.StandardKey.Print, "Print the diagram")
    menu = window.menus["file"]
    following = menu.actions()[menu.actions().index(window.actions["export"]) + 1]
    menu.insertAction(following, action)


def diagram_rect(window: MainWindow) -> QRectF:
    rect = window.scene.items_rect().adjusted(-20, -20, 20, 20)
    return rect if not rect.isEmpty() else QRectF(0, 0, 200, 100)


def print_diagram(window: MainWindow) -> bool:
    """Ask for a printer (the platform's print dialog), then print; False when cancelled."""
    printer = QPrinter(QPrinter.PrinterMode.HighResolution)
    rect = diagram_rect(window)
    printer.setPageOrientation(QPageLayout.Orientation.Landscape if rect.width() > rect.height()
                               else QPageLayout.Orientation.Portrait)
    printer.setDocName(window.document.machine.name or window.document.display_name())
    dialog = QPrintDialog(printer, window)
    dialog.setWindowTitle("Print Diagram")
    if dialog.exec() != QDialog.DialogCode.Accepted:
        return False
    return print_to(window, printer)


def print_to(window: MainWindow, printer: QPrinter) -> bool:
    """Print the diagram on ``printer``, scaled to fit one page; False if it cannot start."""
    source = diagram_rect(window)
    painter = QPainter()
    if not painter.begin(printer):
        window.show_error("Cannot print: the printer did not start")
        return False
    page = printer.pageLayout().paintRectPixels(printer.resolution())
    try:
        paint_page(window, painter, QRectF(0, 0, page.width(), page.height()), source)
    finally:
        painter.end()
    window.show_message(f"Printed {window.document.display_name()}")
    return True


def paint_page(window: MainWindow, painter: QPainter, page: QRectF,
               source: QRectF | None = None) -> None:
    """Draw the diagram (``source``: all of it) onto ``page`` of ``painter``'s device,
    scaled to fit, centred; without the selection."""
    selection = window.document.selected_ids()
    window.document.select([])
    window.scene.exporting = True
    try:
        window.scene.render(painter, page, source or diagram_rect(window),
                            Qt.AspectRatioMode.KeepAspectRatio)
    finally:
        window.scene.exporting = False
        window.document.select(selection)
