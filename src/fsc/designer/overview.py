"""The overview (minimap): the whole diagram small, with the part the canvas shows framed; a
click or a drag there moves the canvas to that place.

It is a second view of the same scene (the items draw themselves as plain boxes and lines
this far out), so it never holds a copy of the design.
"""

from __future__ import annotations

from PySide6.QtCore import QRectF, Qt, QTimer
from PySide6.QtGui import QColor, QMouseEvent, QPainter, QPen, QResizeEvent, QShowEvent
from PySide6.QtWidgets import QGraphicsView

from fsc.designer.scene import DiagramScene
from fsc.designer.view import DiagramView

FRAME = QColor("#e06c00")


class Overview(QGraphicsView):
    def __init__(self, scene: DiagramScene, canvas: DiagramView, parent=None) -> None:
        super().__init__(scene, parent)
        self.setObjectName("overview")
        self.canvas = canvas
        self.setInteractive(False)  # no selection or editing here: only navigation
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.FullViewportUpdate)
        self.setMinimumSize(160, 120)
        self._dragging = False
        # the whole diagram's extent is measured once edits pause, not on every repaint
        self._fit_timer = QTimer(self)
        self._fit_timer.setSingleShot(True)
        self._fit_timer.setInterval(400)
        self._fit_timer.timeout.connect(self._fit_later)
        scene.changed.connect(lambda _rects: self._fit_timer.start())
        canvas.horizontalScrollBar().valueChanged.connect(lambda _v: self.viewport().update())
        canvas.verticalScrollBar().valueChanged.connect(lambda _v: self.viewport().update())
        canvas.zoomChanged.connect(lambda _z: self.viewport().update())
        self._fitted = QRectF()

    def set_document(self, document) -> None:
        """Nothing to do: it shows the window's scene, which follows the document itself."""

    def _fit_later(self) -> None:
        if self.isVisible():
            self.fit()

    def fit(self) -> None:
        """Show the whole diagram."""
        scene = self.scene()
        assert isinstance(scene, DiagramScene)
        rect = scene.items_rect().adjusted(-60, -60, 60, 60)
        if rect.isEmpty():
            rect = QRectF(-300, -200, 600, 400)
        if rect != self._fitted:
            self._fitted = rect
            self.fitInView(rect, Qt.AspectRatioMode.KeepAspectRatio)

    def shown_rect(self) -> QRectF:
        """The part of the scene the canvas shows (framed here)."""
        return self.canvas.mapToScene(self.canvas.viewport().rect()).boundingRect()

    def drawForeground(self, painter: QPainter, rect: QRectF | object) -> None:
        painter.setPen(QPen(FRAME, 0))
        painter.setBrush(QColor(224, 108, 0, 30))
        painter.drawRect(self.shown_rect())

    def showEvent(self, event: QShowEvent) -> None:
        super().showEvent(event)
        self._fitted = QRectF()
        self.fit()

    def resizeEvent(self, event: QResizeEvent) -> None:
        super().resizeEvent(event)
        self._fitted = QRectF()
        self.fit()

    def mousePressEvent(self, event: QMouseEvent) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            self._dragging = True
            self._go(event)

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        if self._dragging:
            self._go(event)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        self._dragging = False

    def wheelEvent(self, event) -> None:
        event.accept()  # the overview always shows everything

    def _go(self, event: QMouseEvent) -> None:
        self.canvas.centerOn(self.mapToScene(event.position().toPoint()))
        self.viewport().update()
        event.accept()
