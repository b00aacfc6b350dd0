"""What a run adds on the diagram to the items' own run marks (:meth:`DiagramScene.show_run`
colours the active chain, the taken transition and the evaluated labels): a flash on the taken
transition, a badge under each transition of the active states saying whether its condition
was evaluated and with what value, and breakpoint dots. Overlay items over the scene's own.

:class:`RunOverlay` is reached through :meth:`DiagramScene.show_run_state`,
:meth:`DiagramScene.clear_run_state` and :meth:`DiagramScene.set_breakpoints`. It reads the
geometry from the scene (state boxes, transition paths and labels), so calling it again after
an edit redraws it where the states now are. Overlay items take no mouse buttons: every click
still reaches the diagram underneath.
"""

from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, Qt, QVariantAnimation
from PySide6.QtGui import QColor, QFontMetricsF, QPainterPath, QPen
from PySide6.QtWidgets import QGraphicsItem, QGraphicsPathItem, QGraphicsSimpleTextItem

from fsc.designer.items import SMALL_FONT

TAKEN = QColor("#ff8c00")
TRUE_BG, FALSE_BG, UNCHECKED_BG, ERROR_BG = (QColor("#d8f3dc"), QColor("#fde2e1"),
                                              QColor("#eceff1"), QColor("#fff3cd"))
BREAKPOINT = QColor("#d32f2f")
Z_MARKS = 100_010.0


def _inert(item: QGraphicsItem, z: float) -> QGraphicsItem:
    item.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
    item.setAcceptHoverEvents(False)
    item.setZValue(z)
    return item


class RunOverlay:
    """Overlay items for one scene; see the module docstring."""

    def __init__(self, scene) -> None:
        self.scene = scene
        self.items: dict[str, list[QGraphicsItem]] = {"taken": [], "values": [],
                                                      "breakpoints": []}
        self.active_ids: tuple[str, ...] = ()
        self.evaluated_in: tuple[str, ...] = ()
        self.taken_id: str | None = None
        self.values: dict[str, bool | None] = {}
        """transition id -> value of its condition in the step shown (None: failed)."""
        self.unchecked: list[str] = []
        """Transitions of the active states that the step did not evaluate."""
        self.breakpoints: set[str] = set()
        self._flash: QVariantAnimation | None = None

    # ---- what is shown ---------------------------------------------------------------------

    def show(self, active_ids, taken_id=None, checked=None, *, flash: bool = False,
             evaluated_in=None) -> None:
        """``evaluated_in``: the states whose transitions the step checked (default: the
        active ones; after a transition they differ)."""
        self.active_ids = tuple(i for i in active_ids if i in self.scene.state_items)
        self.evaluated_in = tuple(i for i in (evaluated_in or active_ids)
                                  if i in self.scene.state_items)
        self.taken_id = taken_id if taken_id in self.scene.transition_items else None
        self.values = {tid: value for tid, value in (checked or ())}
        self.unchecked = []
        if checked is not None:
            for state_id in self.evaluated_in:
                state = self.scene.state_model(state_id)
                self.unchecked += [t.id for t in state.transitions if t.id not in self.values]
        self._draw_taken(flash)
        self._draw_values()

    def clear(self) -> None:
        self.active_ids, self.evaluated_in = (), ()
        self.taken_id, self.values, self.unchecked = None, {}, []
        for key in ("taken", "values"):
            self._remove(key)

    def set_breakpoints(self, ids) -> None:
        self.breakpoints = set(ids)
        self._draw_breakpoints()

    # ---- drawing ---------------------------------------------------------------------------

    def _remove(self, key: str) -> None:
        if key == "taken" and self._flash is not None:
            self._flash.stop()  # it animates the item about to go
            self._flash = None
        for item in self.items[key]:
            if item.scene() is self.scene:
                self.scene.removeItem(item)
        self.items[key] = []

    def _add(self, key: str, item: QGraphicsItem, z: float) -> QGraphicsItem:
        self.scene.addItem(_inert(item, z))
        self.items[key].append(item)
        return item

    def _draw_taken(self, flash: bool) -> None:
        self._remove("taken")
        if self.taken_id is None:
            return
        arrow = self.scene.transition_items[self.taken_id]
        item = QGraphicsPathItem(arrow.path())
        pen = QPen(TAKEN, 7.0)
        pen.setCapStyle(Qt.PenCapStyle.RoundCap)
        item.setPen(pen)
        item.setData(0, self.taken_id)
        self._add("taken", item, Z_MARKS - 20)  # under the arrow it marks
        if flash:
            # a flash, then it stays faintly marked as the last transition taken
            self._flash = QVariantAnimation(self.scene)
            self._flash.setStartValue(1.0)
            self._flash.setEndValue(0.35)
            self._flash.setDuration(700)
            self._flash.valueChanged.connect(lambda v: item.setOpacity(float(v)))
            self._flash.start()
        else:
            item.setOpacity(0.6)

    def _draw_values(self) -> None:
        self._remove("values")
        rows = [(tid, value, True) for tid, value in self.values.items()]
        rows += [(tid, None, False) for tid in self.unchecked]
        for tid, value, checked in rows:
            arrow = self.scene.transition_items.get(tid)
            if arrow is None:
                continue
            if not checked:
                text, bg = "not checked", UNCHECKED_BG
            elif value is None:
                text, bg = "! error", ERROR_BG
            else:
                text, bg = ("✓ true", TRUE_BG) if value else ("✗ false", FALSE_BG)
            badge = Badge(text, bg)
            label = arrow.label_rect()
            badge.setPos(label.center().x() - badge.boundingRect().width() / 2,
                         label.bottom() + 1)
            badge.setData(0, tid)
            badge.setData(1, value if checked else "unchecked")
            self._add("values", badge, Z_MARKS)

    def _draw_breakpoints(self) -> None:
        self._remove("breakpoints")
        for element_id in sorted(self.breakpoints):
            if element_id in self.scene.state_items:
                at = self.scene.state_rect(element_id).topLeft() + QPointF(2, 2)
            elif element_id in self.scene.transition_items:
                at = self.scene.transition_items[element_id].label_rect().topLeft() \
                    + QPointF(-14, 0)
            else:
                continue
            path = QPainterPath()
            path.addEllipse(QRectF(at.x(), at.y(), 11, 11))
            dot = QGraphicsPathItem(path)
            dot.setPen(QPen(QColor("white"), 1.5))
            dot.setBrush(BREAKPOINT)
            dot.setData(0, element_id)
            dot.setToolTip(f"breakpoint on {element_id}")
            self._add("breakpoints", dot, Z_MARKS + 10)

    # ---- for tests and the panel -----------------------------------------------------------

    def marked(self, key: str) -> list[str]:
        """The element ids marked in one layer (``taken``, ``values``, ``breakpoints``), in
        drawing order."""
        return [item.data(0) for item in self.items[key]]


class Badge(QGraphicsSimpleTextItem):
    """A small pill with a condition's value under a transition's label."""

    def __init__(self, text: str, background: QColor) -> None:
        super().__init__(text)
        self.setFont(SMALL_FONT)
        self._background = background
        metrics = QFontMetricsF(SMALL_FONT)
        self._rect = QRectF(-4, -1, metrics.horizontalAdvance(text) + 8, metrics.height() + 2)

    def boundingRect(self) -> QRectF:
        return self._rect

    def paint(self, painter, option, widget=None) -> None:
        painter.setPen(QPen(self._background.darker(150), 0.8))
        painter.setBrush(self._background)
        painter.drawRoundedRect(self._rect, 4, 4)
        super().paint(painter, option, widget)
