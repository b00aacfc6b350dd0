"""Attached controllers on the diagram, each in its own colour: a frame around every state of
its active chain (the leaf's drawn thicker, with the controller's name as a tag) and its last
taken transition traced over the arrow. Several controllers in one state get nested frames, one
ring each, so every robot stays visible.

Overlay items only (they take no mouse buttons and never touch the model); the geometry is
read from the scene, so :meth:`AttachOverlay.redraw` after an edit puts the marks where the
states are now.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QFontMetricsF, QPainterPath, QPen
from PySide6.QtWidgets import QGraphicsItem, QGraphicsPathItem, QGraphicsSimpleTextItem

from fsc.designer.items import SMALL_FONT

Z_ATTACHED = 100_005.0
"""Over the states and arrows, under the run overlay's badges."""
RING = 4.0
"""Pixels between the frames of two controllers around the same state."""


@dataclass
class _Shown:
    colour: QColor
    label: str
    ring: int
    active: tuple[str, ...] = ()
    taken: str | None = None
    items: list[QGraphicsItem] = field(default_factory=list)


class AttachOverlay:
    """The attached controllers' marks on one scene; see the module docstring."""

    def __init__(self, scene) -> None:
        self.scene = scene
        self.shown: dict[str, _Shown] = {}
        """Controller address -> what is drawn for it."""

    def show(self, key: str, colour: str, label: str, active, taken: str | None) -> None:
        """Mark ``key``'s active chain and the transition it took in ``colour``."""
        shown = self.shown.get(key)
        if shown is None:
            ring = min(set(range(len(self.shown) + 1)) - {s.ring for s in self.shown.values()})
            shown = self.shown[key] = _Shown(QColor(colour), label, ring)
        shown.label = label
        active = tuple(active)
        if shown.active == active and shown.taken == taken and shown.items:
            return  # a step that changed nothing on the diagram costs nothing
        shown.active, shown.taken = active, taken
        self._draw(shown)

    def remove(self, key: str) -> None:
        shown = self.shown.pop(key, None)
        if shown is not None:
            self._clear(shown)

    def redraw(self) -> None:
        for shown in self.shown.values():
            self._draw(shown)

    def marked(self, key: str) -> tuple[tuple[str, ...], str | None]:
        """(states framed, transition traced) for ``key`` as drawn now (for tests)."""
        shown = self.shown.get(key)
        if shown is None:
            return (), None
        states = tuple(i.data(1) for i in shown.items if i.data(0) == "state")
        taken = next((i.data(1) for i in shown.items if i.data(0) == "taken"), None)
        return states, taken

    # ---- drawing ----------------------------------------------------------------------------

    def _clear(self, shown: _Shown) -> None:
        for item in shown.items:
            if item.scene() is self.scene:
                self.scene.removeItem(item)
        shown.items = []

    def _add(self, shown: _Shown, item: QGraphicsItem, kind: str, element: str,
             z: float) -> None:
        item.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        item.setAcceptHoverEvents(False)
        item.setZValue(z)
        item.setData(0, kind)
        item.setData(1, element)
        self.scene.addItem(item)
        shown.items.append(item)

    def _draw(self, shown: _Shown) -> None:
        self._clear(shown)
        scene = self.scene
        grow = 3.0 + RING * shown.ring
        leaf = shown.active[-1] if shown.active else None
        for state_id in shown.active:
            if state_id not in scene.state_items:
                continue  # a state the open design does not have (another design runs)
            rect = scene.state_rect(state_id).adjusted(-grow, -grow, grow, grow)
            path = QPainterPath()
            path.addRoundedRect(rect, 10 + grow, 10 + grow)
            frame = QGraphicsPathItem(path)
            frame.setPen(QPen(shown.colour, 3.0 if state_id == leaf else 1.6,
                              Qt.PenStyle.SolidLine if state_id == leaf
                              else Qt.PenStyle.DashLine))
            self._add(shown, frame, "state", state_id, Z_ATTACHED)
            if state_id == leaf:
                # the tags of robots in one state stack up above it, one row per ring
                tag = _Tag(shown.label, shown.colour)
                box = tag.boundingRect()
                tag.setPos(rect.right() - box.width() - 8,
                           rect.top() - (box.height() + 1) * (shown.ring + 1) + grow + 2)
                self._add(shown, tag, "tag", state_id, Z_ATTACHED + 1)
        arrow = scene.transition_items.get(shown.taken) if shown.taken else None
        if arrow is not None and shown.taken is not None:
            trace = QGraphicsPathItem(arrow.path())
            colour = QColor(shown.colour)
            colour.setAlpha(150)
            pen = QPen(colour, 5.0)
            pen.setCapStyle(Qt.PenCapStyle.RoundCap)
            trace.setPen(pen)
            self._add(shown, trace, "taken", shown.taken, Z_ATTACHED - 1)


class _Tag(QGraphicsSimpleTextItem):
    """The controller's name on a pill of its colour."""

    def __init__(self, text: str, colour: QColor) -> None:
        super().__init__(text)
        self.setFont(SMALL_FONT)
        self.setBrush(QBrush(QColor("white")))
        self._colour = colour
        metrics = QFontMetricsF(SMALL_FONT)
        self._rect = QRectF(-4, -1, metrics.horizontalAdvance(text) + 8, metrics.height() + 2)

    def boundingRect(self) -> QRectF:
        return self._rect

    def paint(self, painter, option, widget=None) -> None:
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(self._colour)
        painter.drawRoundedRect(self._rect, 4, 4)
        super().paint(painter, option, widget)
