"""Compare the open design with another version of it (Design ▸ Compare With…).

The dialog draws the open design with what :func:`fsc.diff.diff_machines` found: added states
and transitions green, changed ones amber, the states the other version had and this one has
not as dashed red outlines where they stood; beside it, every change in words (as ``fsc diff``
prints them). A click on a change selects and centres its element in the drawing. The drawing
is the dialog's own (boxes and arrows from the model), so it works on any two designs, also
ones the canvas could not open side by side.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QPainter, QPen, QPolygonF
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QFileDialog,
    QGraphicsItem,
    QGraphicsRectItem,
    QGraphicsScene,
    QGraphicsView,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from fsc.diff import DesignDiff, diff_lines, diff_machines
from fsc.errors import DesignLoadError
from fsc.model import Machine, State

if TYPE_CHECKING:
    from fsc.designer.mainwindow import MainWindow

COLOURS = {
    "added": (QColor("#c8e6c9"), QColor("#2e7d32")),
    "changed": (QColor("#ffe0b2"), QColor("#ef6c00")),
    "removed": (QColor(0, 0, 0, 0), QColor("#c62828")),
    None: (QColor("#ffffff"), QColor("#616161")),
}
"""status -> (fill, pen) of a state box; transitions use the pen colour."""
BOX_HEIGHT = 46.0


def box_of(state: State) -> QRectF:
    """The state's box around its centre (a composite's own size, else one fitting its id)."""
    if state.w is not None and state.h is not None:
        w, h = state.w, state.h
    else:
        w, h = max(110.0, 8.0 * len(state.id) + 24.0), BOX_HEIGHT
    return QRectF(state.x - w / 2, state.y - h / 2, w, h)


def _border_point(rect: QRectF, towards: QPointF) -> QPointF:
    """Where the line from the rectangle's centre to ``towards`` leaves the rectangle."""
    c = rect.center()
    dx, dy = towards.x() - c.x(), towards.y() - c.y()
    if dx == 0 and dy == 0:
        return c
    scale = min(rect.width() / 2 / abs(dx) if dx else math.inf,
                rect.height() / 2 / abs(dy) if dy else math.inf)
    return QPointF(c.x() + dx * scale, c.y() + dy * scale)


class CompareDialog(QDialog):
    """See the module docstring. ``old`` is the other version, ``new`` the open design."""

    def __init__(self, old: Machine, new: Machine, diff: DesignDiff, *, old_name: str,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle(f"Compare with {old_name}")
        self.setObjectName("compareDialog")
        self.old, self.new, self.diff = old, new, diff
        self.status = diff.status_of_new()
        self.scene = QGraphicsScene(self)
        self.items: dict[str, QGraphicsItem] = {}
        """Element id -> its drawing (removed states by their id in the other version)."""
        self._draw()
        self.view = QGraphicsView(self.scene)
        self.view.setObjectName("compareView")
        self.view.setRenderHint(QPainter.RenderHint.Antialiasing)
        self.changes = QListWidget()
        self.changes.setObjectName("compareChanges")
        self.changes.setWordWrap(True)
        self._list()
        self.changes.currentRowChanged.connect(self.reveal_change)
        splitter = QSplitter()
        splitter.addWidget(self.view)
        splitter.addWidget(self.changes)
        splitter.setSizes([640, 420])
        counts = self._counts()
        summary = QLabel(f"{old_name} → this design: {counts}")
        summary.setObjectName("compareSummary")
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addWidget(summary)
        layout.addWidget(splitter, 1)
        layout.addWidget(buttons)
        self.resize(1100, 640)

    def _counts(self) -> str:
        if self.diff.same:
            return "the same design"
        kinds = [c.kind for c in self.diff.changes]
        parts = [f"{kinds.count('added')} added", f"{kinds.count('removed')} removed",
                 f"{len(kinds) - kinds.count('added') - kinds.count('removed')} changed"]
        if self.diff.layout:
            parts.append("layout changed")
        return ", ".join(parts)

    # ---- drawing ---------------------------------------------------------------------------

    def _draw(self) -> None:
        boxes = {s.id: box_of(s) for s in self.new.all_states()}
        # composites first, so their children are drawn over them
        for state in sorted(self.new.all_states(), key=lambda s: not s.is_composite):
            self._state(state, boxes[state.id], self.status.get(state.id))
        for change in self.diff.removed():
            if change.element == "state":
                old_state = self.old.find_state(change.id)
                if old_state is not None:
                    self._state(old_state, box_of(old_state), "removed")
        # transitions between the same two states are drawn side by side, not on one line
        between: dict[frozenset[str], list[str]] = {}
        for source, transition in self.new.all_transitions():
            pair = frozenset((source.id, transition.target or source.id))
            between.setdefault(pair, []).append(transition.id)
        for source, transition in self.new.all_transitions():
            start = boxes[source.id]
            end = boxes.get(transition.target or source.id, start)
            side_by_side = between[frozenset((source.id, transition.target or source.id))]
            offset = (side_by_side.index(transition.id) - (len(side_by_side) - 1) / 2) * 16.0
            self._arrow(transition.id, start, end, self.status.get(transition.id), offset)

    def _state(self, state: State, rect: QRectF, status: str | None) -> None:
        fill, pen_colour = COLOURS[status]
        item = QGraphicsRectItem(rect)
        pen = QPen(pen_colour, 2.5 if status else 1.2)
        if status == "removed":
            pen.setStyle(Qt.PenStyle.DashLine)
        item.setPen(pen)
        item.setBrush(QBrush(fill))
        item.setZValue(0 if state.is_composite else 1)
        item.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable)
        item.setToolTip(f"{state.id}: {status or 'unchanged'}")
        self.scene.addItem(item)
        label = self.scene.addSimpleText(state.id + (" (removed)" if status == "removed" else ""))
        label.setBrush(QBrush(pen_colour))
        bounds = label.boundingRect()
        top = rect.top() + 4 if state.is_composite else rect.center().y() - bounds.height() / 2
        label.setPos(rect.center().x() - bounds.width() / 2, top)
        label.setZValue(3)
        self.items[state.id] = item

    def _arrow(self, tid: str, start: QRectF, end: QRectF, status: str | None,
               offset: float = 0.0) -> None:
        _, colour = COLOURS[status]
        pen = QPen(colour, 2.5 if status else 1.2)
        if start == end:  # a self loop: a small loop above the box
            top = QPointF(start.center().x(), start.top())
            path_rect = QRectF(top.x() - 14, top.y() - 26, 28, 28)
            loop = self.scene.addEllipse(path_rect, pen)
            loop.setZValue(2)
            loop.setToolTip(f"{tid}: {status or 'unchanged'}")
            self.items[tid] = loop
            return
        a = _border_point(start, end.center())
        b = _border_point(end, start.center())
        length = math.hypot(b.x() - a.x(), b.y() - a.y()) or 1.0
        # the same side for both directions of a pair: the normal of the pair's sorted order
        sign = 1.0 if (start.center().x(), start.center().y()) < \
            (end.center().x(), end.center().y()) else -1.0
        shift = QPointF(-(b.y() - a.y()) / length, (b.x() - a.x()) / length) * offset * sign
        a, b = a + shift, b + shift
        line = self.scene.addLine(QLineF(a, b), pen)
        line.setZValue(2)
        line.setToolTip(f"{tid}: {status or 'unchanged'}")
        line.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable)
        angle = math.atan2(b.y() - a.y(), b.x() - a.x())
        head = QPolygonF([b, b - QPointF(math.cos(angle - 0.4) * 12, math.sin(angle - 0.4) * 12),
                          b - QPointF(math.cos(angle + 0.4) * 12, math.sin(angle + 0.4) * 12)])
        self.scene.addPolygon(head, pen, QBrush(colour)).setZValue(2)
        label = self.scene.addSimpleText(tid)
        label.setBrush(QBrush(colour))
        middle = (a + b) / 2
        label.setPos(middle.x() + 4, middle.y() - 16)
        label.setZValue(3)
        self.items[tid] = line

    # ---- the list ----------------------------------------------------------------------------

    def _list(self) -> None:
        lines = diff_lines(self.diff)
        colours = {"added": "#2e7d32", "removed": "#c62828"}
        for change, line in zip(self.diff.changes, lines, strict=False):
            item = QListWidgetItem(line)
            item.setForeground(QBrush(QColor(colours.get(change.kind, "#b25400"))))
            item.setData(Qt.ItemDataRole.UserRole, change.id)
            self.changes.addItem(item)
        if self.diff.layout:
            item = QListWidgetItem(lines[-1])
            item.setForeground(QBrush(QColor("#616161")))
            self.changes.addItem(item)
        if self.diff.same:
            self.changes.addItem("The two designs are the same.")

    def reveal_change(self, row: int) -> None:
        """Select and centre the element of change ``row`` (if it is drawn)."""
        item = self.changes.item(row)
        element = item.data(Qt.ItemDataRole.UserRole) if item is not None else None
        self.scene.clearSelection()
        drawn = self.items.get(element) if element else None
        if drawn is not None:
            drawn.setSelected(True)
            self.view.centerOn(drawn)


def compare_with(window: MainWindow, path: str | Path | None = None) -> CompareDialog | None:
    """Ask for another version of the design (unless ``path``) and show the comparison."""
    from fsc.diff.semantic import solver_prover
    from fsc.io.fsc_format import read_fsc

    if path is None:
        start = str(window.document.path.parent) if window.document.path else ""
        name, _ = QFileDialog.getOpenFileName(window, "Compare with", start,
                                              "Designs (*.fsc)")
        if not name:
            return None
        path = name
    try:
        old = read_fsc(path).machine
    except DesignLoadError as exc:
        window.show_message(f"Compare: cannot read {path}: {exc.message}")
        return None
    new = window.document.machine
    diff = diff_machines(old, new, prove_equivalent=solver_prover(window.document.profile))
    dialog = CompareDialog(old, new, diff, old_name=Path(path).name, parent=window)
    dialog.show()
    dialog.view.fitInView(dialog.scene.itemsBoundingRect().adjusted(-40, -40, 40, 40),
                          Qt.AspectRatioMode.KeepAspectRatio)
    return dialog
