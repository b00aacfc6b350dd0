"""The Problems panel: the checker's diagnostics of the open design.

Lists ``Document.diagnostics()`` (errors first, then warnings and notes, each in file order)
with severity, message, element and line; a summary says how many of each. Clicking a row
selects its element through ``Document.select`` (a diagnostic about the machine or the file
selects the machine) and emits :attr:`ProblemsPanel.diagnosticActivated`, so the main window can
bring the element into view.

After a change the list is refreshed on a short timer, so a drag that changes the model many
times a second runs the checker once it pauses, not on every step. The rows are a table model
over the list of diagnostics (:class:`ProblemsModel`): a cell's text, icon and tooltip are made
when the view shows it, so a refresh of a big design's thousands of findings is one reset.

A finding of the guard analysis that names other transitions (the ones that shadow a
transition, the other one of an overlapping pair) selects them too, and the line under the list
shows its evidence: the inputs that make both guards true, or the covering transitions.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import (
    QAbstractTableModel,
    QModelIndex,
    QObject,
    QPersistentModelIndex,
    Qt,
    QTimer,
    Signal,
)
from PySide6.QtGui import QIcon
from PySide6.QtWidgets import (
    QAbstractItemView,
    QHeaderView,
    QLabel,
    QStyle,
    QTableView,
    QVBoxLayout,
    QWidget,
)

from fsc.designer.progress import FILL_DELAY_MS, fills_later
from fsc.diagnostics import Diagnostic, Severity

DIAGNOSTIC_ROLE = Qt.ItemDataRole.UserRole + 1
AnyIndex = QModelIndex | QPersistentModelIndex
_ROW_FLAGS = (Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable  # not editable
              | Qt.ItemFlag.ItemNeverHasChildren)  # (so the view asks no row for children)
_ORDER = {Severity.ERROR: 0, Severity.WARNING: 1, Severity.NOTE: 2}
_ICONS = {
    Severity.ERROR: QStyle.StandardPixmap.SP_MessageBoxCritical,
    Severity.WARNING: QStyle.StandardPixmap.SP_MessageBoxWarning,
    Severity.NOTE: QStyle.StandardPixmap.SP_MessageBoxInformation,
}


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def evidence(d: Diagnostic) -> str:
    """The line under the list for a selected diagnostic: its witness and related elements."""
    parts = []
    if d.witness:
        shown = ", ".join(f"{name.replace('@', ' of ')} = {_literal(value)}"
                          for name, value in d.witness)
        parts.append(f"Witness: {shown}")
    if d.related:
        label = "Taken instead" if d.code == "shadowed-transition" else "With"
        parts.append(f"{label}: {', '.join(d.related)}")
    return "; ".join(parts)


def _literal(value: bool | int | float) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value)


def summary(diagnostics: list[Diagnostic]) -> str:
    """``"2 errors, 1 warning"``; ``"No problems"`` when there are none."""
    counts = {s: sum(1 for d in diagnostics if d.severity is s) for s in _ORDER}
    parts = [_plural(counts[Severity.ERROR], "error"),
             _plural(counts[Severity.WARNING], "warning")]
    if counts[Severity.NOTE]:
        parts.append(_plural(counts[Severity.NOTE], "note"))
    return ", ".join(parts) if diagnostics else "No problems"


def place(d: Diagnostic) -> str:
    """The Line column: ``"12:5"``, ``"12"``, or ``""`` for a diagnostic without a line."""
    if d.line is None:
        return ""
    return f"{d.line}" + (f":{d.column}" if d.column is not None else "")


class ProblemsModel(QAbstractTableModel):
    """The rows of the panel over a list of diagnostics: each cell's text, icon and tooltip
    is made when a view asks for it (a view asks only for the rows it shows), so a refresh of
    thousands of findings costs a reset, not a widget item per cell."""

    HEADERS = ("Severity", "Element", "Line", "Message")
    SEVERITY, ELEMENT, LINE, MESSAGE = range(4)

    def __init__(self, icons: dict[Severity, QIcon], parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._icons = icons
        self._rows: list[Diagnostic] = []

    def set_diagnostics(self, diagnostics: list[Diagnostic]) -> None:
        """Show ``diagnostics``, in this order."""
        self.beginResetModel()
        self._rows = list(diagnostics)
        self.endResetModel()

    def diagnostic(self, row: int) -> Diagnostic:
        return self._rows[row]

    def diagnostics(self) -> list[Diagnostic]:
        """The diagnostics shown, in the order shown."""
        return list(self._rows)

    def rowCount(self, parent: AnyIndex = QModelIndex()) -> int:  # noqa: B008 (Qt's API)
        return 0 if parent.isValid() else len(self._rows)

    def columnCount(self, parent: AnyIndex = QModelIndex()) -> int:  # noqa: B008 (Qt's API)
        return 0 if parent.isValid() else len(self.HEADERS)

    def headerData(self, section: int, orientation: Qt.Orientation,
                   role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        if (orientation == Qt.Orientation.Horizontal and role == Qt.ItemDataRole.DisplayRole
                and 0 <= section < len(self.HEADERS)):
            return self.HEADERS[section]
        return None

    def flags(self, index: AnyIndex) -> Qt.ItemFlag:
        # (asked for every cell a view lays out: a constant)
        return _ROW_FLAGS if index.isValid() else Qt.ItemFlag.NoItemFlags

    def data(self, index: AnyIndex,
             role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        if not index.isValid() or index.row() >= len(self._rows):
            return None
        d = self._rows[index.row()]
        column = index.column()
        if role == Qt.ItemDataRole.DisplayRole:
            if column == self.SEVERITY:
                return str(d.severity)
            if column == self.ELEMENT:
                return d.element or ""
            if column == self.LINE:
                return place(d)
            return d.message
        if role == DIAGNOSTIC_ROLE:
            return d
        if role == Qt.ItemDataRole.DecorationRole and column == self.SEVERITY:
            return self._icons.get(d.severity)
        if role == Qt.ItemDataRole.ToolTipRole and column == self.MESSAGE:
            return d.format()
        return None


class ProblemsPanel(QWidget):
    """The diagnostics of the document; a click selects the element concerned."""

    diagnosticActivated = Signal(object)
    """The :class:`~fsc.diagnostics.Diagnostic` the user clicked."""
    diagnosticOpened = Signal(object)
    """The diagnostic the user double-clicked (open the element's editor at it)."""

    REFRESH_DELAY_MS = 150

    def __init__(self, document=None, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = None
        self._shown_from: list[Diagnostic] | None = None
        """The document's list the rows were made from: the document keeps it until the
        design changes (a move keeps it), so the same list means the same rows."""
        self.summary = QLabel()
        self.summary.setObjectName("problemsSummary")
        self.model = ProblemsModel(
            {severity: self.style().standardIcon(icon) for severity, icon in _ICONS.items()},
            self)
        # a table, not a tree: a tree view lays out every row after each refresh (a call into
        # the model per row), a table only the rows it shows
        self.view = QTableView()
        self.view.setModel(self.model)
        self.view.setShowGrid(False)
        self.view.setWordWrap(False)
        self.view.setTabKeyNavigation(False)
        self.view.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.view.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.view.setAlternatingRowColors(True)
        self.view.setHorizontalScrollMode(QAbstractItemView.ScrollMode.ScrollPerPixel)
        rows = self.view.verticalHeader()
        rows.hide()
        rows.setSectionResizeMode(QHeaderView.ResizeMode.Fixed)
        rows.setDefaultSectionSize(self.fontMetrics().height() + 4)
        header = self.view.horizontalHeader()
        header.setDefaultAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter)
        header.setHighlightSections(False)
        header.setStretchLastSection(True)
        self.view.setColumnWidth(0, 90)
        self.view.setColumnWidth(1, 140)
        self.view.setColumnWidth(2, 60)  # the message, last, takes the rest
        self.view.clicked.connect(self._activate)
        self.view.activated.connect(self._activate)  # Enter on a row, as a click
        self.view.doubleClicked.connect(self._open)

        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(self.REFRESH_DELAY_MS)
        self._timer.timeout.connect(self.refresh)

        self.details = QLabel()
        self.details.setObjectName("problemDetails")
        self.details.setWordWrap(True)
        self.details.setTextFormat(Qt.TextFormat.PlainText)
        self.details.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.details.hide()

        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.summary)
        layout.addWidget(self.view, 1)
        layout.addWidget(self.details)
        self.set_document(document)

    def set_document(self, document) -> None:
        if self.document is not None:
            self.document.changed.disconnect(self.schedule_refresh)
            self.document.diagnosticsChanged.disconnect(self.schedule_refresh)
        self.document = document
        if document is not None:
            document.changed.connect(self.schedule_refresh)
            # the guard analysis proves a big design a slice at a time: more findings come
            document.diagnosticsChanged.connect(self.schedule_refresh)
        if document is not None and fills_later(document.machine):
            # a big design: the canvas paints first, the check follows between events
            self._shown_from = None
            self.model.set_diagnostics([])
            self.summary.setText("Checking\u2026")
            self._timer.start(FILL_DELAY_MS)
            return
        self.refresh()

    def schedule_refresh(self) -> None:
        # restarts: one refresh after the last change of a burst
        self._timer.start(self.REFRESH_DELAY_MS)

    def diagnostics(self) -> list[Diagnostic]:
        """The diagnostics shown, in the order shown."""
        return self.model.diagnostics()

    def refresh(self) -> None:
        self._timer.stop()
        found: list[Diagnostic] = (self.document.diagnostics() if self.document is not None
                                   else [])
        if found is self._shown_from and found:
            return  # nothing new to show (a drag of a thousand states rebuilt every row)
        self._shown_from = found
        shown = sorted(
            found, key=lambda d: (_ORDER.get(d.severity, 3), d.line or 0, d.column or 0))
        self.model.set_diagnostics(shown)
        self.summary.setText(summary(shown))
        self._show_details(None)

    def _activate(self, index: QModelIndex) -> None:
        if not index.isValid() or self.document is None:
            return
        diagnostic = index.siblingAtColumn(0).data(DIAGNOSTIC_ROLE)
        element = diagnostic.element
        if element and self.document.kind_of(element) in ("state", "transition"):
            related = [r for r in diagnostic.related if self.document.kind_of(r) == "transition"]
            self.document.select([element, *related])
        else:
            self.document.select([""])
        self._show_details(diagnostic)
        # the details line, shown now, takes room from the list: keep the clicked row in view
        row = QPersistentModelIndex(index)
        QTimer.singleShot(0, self, lambda: row.isValid() and self.view.scrollTo(
            QModelIndex(row)))
        self.diagnosticActivated.emit(diagnostic)

    def _show_details(self, diagnostic: Diagnostic | None) -> None:
        text = evidence(diagnostic) if diagnostic is not None else ""
        self.details.setText(text)
        self.details.setVisible(bool(text))

    def _open(self, index: QModelIndex) -> None:
        if index.isValid() and self.document is not None:
            self.diagnosticOpened.emit(index.siblingAtColumn(0).data(DIAGNOSTIC_ROLE))
