"""The canvas widget: a QGraphicsView over the diagram with zoom (wheel and shortcuts), fit,
panning with the middle button, rubber-band selection and the toolbox's drops (forwarded to
the scene)."""

from __future__ import annotations

from typing import cast

from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QMouseEvent, QPainter, QPixmapCache, QTransform, QWheelEvent
from PySide6.QtWidgets import QGraphicsView

from fsc.designer.items import SIMPLE_BELOW
from fsc.designer.scene import DiagramScene

MIN_ZOOM, MAX_ZOOM = 0.05, 8.0
STEP = 1.2
PIXMAP_CACHE_KB = 96 * 1024


class DiagramView(QGraphicsView):
    zoomChanged = Signal(float)

    def __init__(self, scene: DiagramScene, parent=None) -> None:
        super().__init__(scene, parent)
        self.setRenderHints(QPainter.RenderHint.Antialiasing
                            | QPainter.RenderHint.TextAntialiasing)
        self.setDragMode(QGraphicsView.DragMode.RubberBandDrag)
        self.setTransformationAnchor(QGraphicsView.ViewportAnchor.AnchorUnderMouse)
        self.setResizeAnchor(QGraphicsView.ViewportAnchor.AnchorViewCenter)
        self.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.SmartViewportUpdate)
        self.setAcceptDrops(True)
        self.setMouseTracking(True)
        self._pan_from: QPointF | None = None
        # the items draw into pixmaps that are blitted after (see items.py): room for the
        # boxes of a large design
        QPixmapCache.setCacheLimit(max(QPixmapCache.cacheLimit(), PIXMAP_CACHE_KB))

    def zoom(self) -> float:
        return self.transform().m11()

    def set_zoom(self, factor: float) -> None:
        factor = max(MIN_ZOOM, min(MAX_ZOOM, factor))
        current = self.zoom()
        if current > 0 and abs(factor - current) > 1e-9:
            self.scale(factor / current, factor / current)
            self._tell_far_out()
            self.zoomChanged.emit(self.zoom())

    def _tell_far_out(self) -> None:
        far = self.zoom() < SIMPLE_BELOW
        # far out the scene draws the whole design as the background: kept as a picture, so a
        # drag or a scroll does not draw thousands of boxes again
        self.setCacheMode(QGraphicsView.CacheModeFlag.CacheBackground if far
                          else QGraphicsView.CacheModeFlag.CacheNone)
        cast(DiagramScene, self.scene()).set_far_out(far, self.zoom())

    def zoom_in(self) -> None:
        self.set_zoom(self.zoom() * STEP)

    def zoom_out(self) -> None:
        self.set_zoom(self.zoom() / STEP)

    def reset_zoom(self) -> None:
        self.set_zoom(1.0)

    def fit(self) -> None:
        """Show the whole diagram (never magnified above 100 %)."""
        # scene() is typed QGraphicsScene; this view is only ever built over a DiagramScene
        rect = cast(DiagramScene, self.scene()).items_rect()
        if rect.isEmpty():
            rect = QRectF(-200, -150, 400, 300)
        # within the zoom range: never magnified, and never below the smallest zoom (Zoom Out
        # after Fit would otherwise jump up to it, that is zoom in)
        zoom = min(1.0, max(MIN_ZOOM, self.fit_zoom(rect.adjusted(-40, -40, 40, 40))))
        if zoom != self.zoom():  # (a fit again to the same design changes nothing)
            self.setTransform(QTransform.fromScale(zoom, zoom))
            self._tell_far_out()
        self.centerOn(rect.center())
        self.zoomChanged.emit(self.zoom())

    def fit_zoom(self, rect: QRectF) -> float:
        """The zoom at which ``rect`` fills the view (as QGraphicsView.fitInView, keeping the
        aspect ratio: two pixels of margin), computed alike every time for the same rect."""
        room = self.viewport().rect().adjusted(2, 2, -2, -2)
        if room.isEmpty() or rect.isEmpty():
            return self.zoom()
        return min(room.width() / rect.width(), room.height() / rect.height())

    # the middle button drags the canvas (the left one selects and moves states)
    def mousePressEvent(self, event: QMouseEvent) -> None:
        if event.button() == Qt.MouseButton.MiddleButton:
            self._pan_from = event.position()
            self.viewport().setCursor(Qt.CursorShape.ClosedHandCursor)
            event.accept()
            return
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        start = self._pan_from
        if start is not None:
            delta = event.position() - start
            self._pan_from = event.position()
            self.horizontalScrollBar().setValue(self.horizontalScrollBar().value()
                                                - round(delta.x()))
            self.verticalScrollBar().setValue(self.verticalScrollBar().value()
                                              - round(delta.y()))
            event.accept()
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        if event.button() == Qt.MouseButton.MiddleButton and self._pan_from is not None:
            self._pan_from = None
            self.viewport().unsetCursor()
            event.accept()
            return
        super().mouseReleaseEvent(event)

    def wheelEvent(self, event: QWheelEvent) -> None:
        # as in most editors: the wheel (and a touchpad's two fingers) scrolls, Ctrl+wheel
        # (and a pinch, which Qt sends as Ctrl+wheel) zooms under the pointer
        delta = event.angleDelta().y()
        if delta == 0 or not event.modifiers() & Qt.KeyboardModifier.ControlModifier:
            super().wheelEvent(event)
            return
        # one notch (120) is one zoom step; touchpads send smaller deltas
        self.set_zoom(self.zoom() * STEP ** (delta / 120.0))
        event.accept()

    def zoom_to(self, rect: QRectF) -> None:
        """Show ``rect`` (scene units) as large as fits, within the zoom range."""
        if rect.isEmpty():
            return
        self.fitInView(rect.adjusted(-40, -40, 40, 40), Qt.AspectRatioMode.KeepAspectRatio)
        self.set_zoom(min(MAX_ZOOM / 4, max(MIN_ZOOM, self.zoom())))
        self.centerOn(rect.center())
        self.zoomChanged.emit(self.zoom())
