"""File > Print…: the platform's print dialog, then the diagram scaled onto one page; here
printed to a PDF file (offscreen), whose page holds the drawn diagram."""

from __future__ import annotations

from PySide6.QtCore import QRectF
from PySide6.QtGui import QColor, QImage, QKeySequence, QPageLayout, QPainter
from PySide6.QtPrintSupport import QPrintDialog, QPrinter
from PySide6.QtWidgets import QDialog

from fsc.designer import printing


def design(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Search")
    doc.add_state(600, 0, state_id="Kick")
    doc.add_transition("Search", "Kick", "robot.b0", transition_id="Seen")
    doc.set_state_color(["Kick"], "#fbd3c0")
    doc.add_note(300, 150, "printed too")


def test_print_asks_for_a_printer_and_prints_the_diagram_to_pdf(window, tmp_path,
                                                                monkeypatch):
    design(window)
    action = window.actions["print"]
    assert action.shortcut() == QKeySequence(QKeySequence.StandardKey.Print)
    out = tmp_path / "diagram.pdf"
    asked = []

    def accept(dialog: QPrintDialog) -> int:
        # what the user picks in the dialog: a PDF file
        printer = dialog.printer()
        asked.append(printer.pageLayout().orientation())
        printer.setOutputFormat(QPrinter.OutputFormat.PdfFormat)
        printer.setOutputFileName(str(out))
        return QDialog.DialogCode.Accepted

    monkeypatch.setattr(QPrintDialog, "exec", accept)
    action.trigger()
    assert asked == [QPageLayout.Orientation.Landscape]  # a wide design: a wide page
    data = out.read_bytes()
    assert data.startswith(b"%PDF") and data.count(b"/Type /Page") - data.count(
        b"/Type /Pages") == 1
    assert len(data) > 3000  # states, arrow, note drawn (an empty page is ~1 kB)


def test_a_cancelled_print_dialog_prints_nothing(window, tmp_path, monkeypatch):
    design(window)
    monkeypatch.setattr(QPrintDialog, "exec", lambda dialog: QDialog.DialogCode.Rejected)
    assert printing.print_diagram(window) is False


def test_the_printed_page_shows_the_whole_diagram_fitted(window, tmp_path):
    """What print_to draws on a page, painted into an image of an A4 landscape page's
    proportions: the diagram is scaled to fit and centred, every state on it."""
    design(window)
    window.document.select(["Search"])
    image = QImage(1169, 826, QImage.Format.Format_ARGB32)
    image.fill(QColor("white"))
    painter = QPainter(image)
    printing.paint_page(window, painter, QRectF(image.rect()))
    painter.end()
    image.save(str(tmp_path / "printed_page.png"))
    assert window.document.selected_ids() == ["Search"]  # not printed, and kept
    # the coloured state is on the page (its fill colour is found), the page is not blank
    colours = {image.pixelColor(x, y).name() for x in range(0, 1169, 7)
               for y in range(0, 826, 7)}
    assert "#fbd3c0" in colours and "#fff8c4" in colours  # Kick's colour, the note
    printer = QPrinter(QPrinter.PrinterMode.HighResolution)
    printer.setOutputFormat(QPrinter.OutputFormat.PdfFormat)
    printer.setOutputFileName(str(tmp_path / "page.pdf"))
    assert printing.print_to(window, printer)
    assert (tmp_path / "page.pdf").read_bytes().startswith(b"%PDF")
