"""Scene items: a state box and a transition arrow. Each holds only its element's id.

An item draws from the model through its scene (:class:`~fsc.designer.scene.DiagramScene`),
which keeps an id -> model object index and the geometry of every state box. When the model
changes, the scene calls :meth:`StateItem.sync` / :meth:`TransitionItem.sync` on the items
concerned; items never hold the truth and never edit the model themselves.
"""

from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING

from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFont,
    QFontMetricsF,
    QPainter,
    QPainterPath,
    QPainterPathStroker,
    QPen,
    QPolygonF,
)
from PySide6.QtWidgets import QGraphicsItem, QGraphicsRectItem, QStyleOptionGraphicsItem, QWidget

from fsc.routing import smooth

if TYPE_CHECKING:
    from fsc.designer.scene import DiagramScene

GRID = 10.0
"""Positions snap to this grid (scene units)."""
STATE_MIN_W = 120.0
TITLE_H = 26.0
ACTION_H = 15.0
MAX_ACTION_LINES = 4
BORDER_BAND = 7.0
"""Pressing this close to a state's edge starts drawing a transition instead of a move (at
most: the band is BAND_PX screen pixels, none when zoomed out below BAND_MIN_ZOOM)."""
BAND_PX = 5.0
BAND_MIN_ZOOM = 0.5
HANDLE = 10.0
"""Size of a composite state's resize handle (bottom-right corner)."""
COMPOSITE_MIN = (220.0, 140.0)
COMPOSITE_MARGIN = 24.0
LANE = 34.0
"""Distance between parallel transitions between one pair of states."""
LONG_EDGE_PX = 1500.0
FAR_OUT = 0.5
"""Below this zoom, arrows are drawn without antialiasing (and below half of it, unlabelled)."""
SIMPLE_BELOW = 0.15
"""Below this zoom, states are plain boxes and arrows plain lines (a huge design seen whole)."""

STATE_FILL = QColor("#eaf2fb")
COMPOSITE_FILL = QColor("#f6f8fa")
TITLE_FILL = QColor("#d5e3f3")
STATE_PEN = QColor("#2f5f8f")
SELECTED = QColor("#e06c00")
TEXT = QColor("#1b1f23")
ACTION_TEXT = QColor("#4a5560")
EDGE = QColor("#3c4650")
LABEL_BG = QColor(255, 255, 255, 215)
ACTIVE = QColor("#2e7d32")
ACTIVE_FILL = QColor("#dcf2de")
CHECKED_TRUE = QColor("#c8ecc9")
CHECKED_FALSE = QColor("#f8d2d0")
LABEL_BACKGROUNDS = {True: CHECKED_TRUE, False: CHECKED_FALSE, "taken": CHECKED_TRUE}
"""An arrow's label background while a run is shown, by its run mark."""
INCLUDE_FILL = QBrush(QColor("#eef1f4"), Qt.BrushStyle.Dense6Pattern)
"""The body of a state whose contents are another file's (read only)."""
INCLUDE_STATE = QColor(255, 255, 255, 200)
INCLUDE_EDGE = QColor("#8795a1")
INCLUDE_SIZE = (260.0, 170.0)
"""The box of a state that reuses a design: room for the design in miniature."""
DROP_FILL = QColor(224, 108, 0, 40)

TITLE_FONT = QFont()
TITLE_FONT.setPointSizeF(10.0)
TITLE_FONT.setBold(True)
SMALL_FONT = QFont()
SMALL_FONT.setPointSizeF(8.5)
BADGE_FONT = QFont()
BADGE_FONT.setPointSizeF(8.0)
BADGE_FONT.setBold(True)


def snap(value: float) -> float:
    return round(value / GRID) * GRID


ERROR_MARK = QColor("#c62828")
WARNING_MARK = QColor("#e69500")
DASHED_CODES = frozenset({"dead-transition", "shadowed-transition"})
"""Findings that mean a transition can never be taken: its arrow is dashed."""
OVERLAP_CODES = frozenset({"overlapping-transitions"})
"""Findings drawn as an amber dot on the label (both transitions of the pair)."""


def whole_pixels(rect: QRectF, zoom: float) -> QRectF:
    """``rect`` grown to a whole number of device pixels at ``zoom``. Qt draws an item's
    cached picture afresh when the rounded size of its place on the screen changes, which
    a move by a fraction of a pixel did to about half the items of a moved selection; with
    whole pixels that size stays, and a move or its undo blits the pictures it has."""
    return QRectF(rect.left(), rect.top(), math.ceil(rect.width() * zoom - 1e-6) / zoom,
                  math.ceil(rect.height() * zoom - 1e-6) / zoom)


class WholePixelItem(QGraphicsRectItem):
    """An item whose bounds are its extent rounded up to whole device pixels at the view's
    zoom (see :func:`whole_pixels`); a subclass sets the extent with :meth:`_set_extent`.

    The bounds are the rectangle of a pen-less ``QGraphicsRectItem``, so Qt reads them in
    C++: its item index and painting ask for an item's bounds several times per item and
    pass, which through a Python ``boundingRect`` cost more than the move itself on a big
    design. Setting the rectangle tells Qt of a change of the bounds (and only then: a
    redraw inside the same bounds does not make Qt index the item again). A subclass draws
    everything in its own ``paint``."""

    def __init__(self) -> None:
        super().__init__()
        self.setPen(Qt.PenStyle.NoPen)
        self._pixel_zoom = 1.0
        """The zoom the bounds are whole pixels at (the view's)."""
        self._extent = QRectF()
        """What the item draws on, before its rounding to whole pixels (the same at any zoom)."""
        self._bounds = QRectF()

    def extent(self) -> QRectF:
        """Where the item draws in the scene, at any zoom: what a fit of the view measures."""
        return self._extent.translated(self.pos())

    def _set_extent(self, extent: QRectF) -> None:
        self._extent = extent
        self._bounds = whole_pixels(extent, self._pixel_zoom)
        self.setRect(self._bounds)

    def set_pixel_zoom(self, zoom: float) -> None:
        """The view's zoom changed: the bounds become whole pixels at the new one."""
        if zoom != self._pixel_zoom:
            self._pixel_zoom = zoom
            self._bounds = whole_pixels(self._extent, zoom)
            self.setRect(self._bounds)


def worst_mark(marks) -> QColor | None:
    """The colour of the worst problem among ``marks`` (None: none worth colouring)."""
    severities = {str(d.severity) for d in marks}
    if "error" in severities:
        return ERROR_MARK
    if "warning" in severities:
        return WARNING_MARK
    return None


def marks_text(marks) -> str:
    return "".join(f"\n{d.severity}: {d.message}" for d in marks)


def paint_badge(painter: QPainter, centre: QPointF, colour: QColor) -> None:
    """A small round "!" badge: a problem of the element it sits on."""
    painter.setPen(QPen(QColor("white"), 1.2))
    painter.setBrush(colour)
    painter.drawEllipse(centre, 6.5, 6.5)
    painter.setFont(BADGE_FONT)
    painter.drawText(QRectF(centre.x() - 6.5, centre.y() - 6.5, 13, 13),
                     Qt.AlignmentFlag.AlignCenter, "!")


class StateItem(WholePixelItem):
    """A state's box: title, actions, initial marker; a container when composite."""

    # PySide6's stubs lack QGraphicsItem.UserType (an int, 65536, at run time)
    Type = QGraphicsItem.UserType + 1  # type: ignore[attr-defined]

    def __init__(self, state_id: str) -> None:
        super().__init__()
        self.element_id = state_id
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable)
        self.setAcceptHoverEvents(True)
        # drawn once into a pixmap and blitted after: a drag of many states moves pictures
        # instead of painting every box again in Python
        self.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        self._size = (STATE_MIN_W, TITLE_H)
        self._composite = False
        self._collapsed = 0
        """A collapsed composite: how many states it hides (0: not collapsed)."""
        self._fills: tuple[QColor, QColor, QColor] | None = None
        """The state's own colour: (body, container body, title bar); None: the defaults."""
        self._initial = False
        self._actions: list[str] = []
        self.signature: tuple | None = None
        """What the item was last drawn from (the scene skips re-syncing an unchanged item)."""
        self.run_mark: str | None = None
        """``"active"`` while a run shows this state in the active chain (not model data)."""
        self.run_leaf = False
        """While a run is shown: this state is the active leaf (the innermost active one)."""
        self._include = None
        """The preview of the design this state reuses (``src=``), or None."""
        self.drop_mark = False
        """True while dragged states would be nested in this one on release."""
        self._title_rest = QRectF()
        self.marks: tuple = ()
        """The diagnostics about this state (the scene sets them): a badge and the tooltip."""

    def type(self) -> int:
        return self.Type

    # ---- geometry, from the scene's index of the model ----------------------------------

    def sync(self, scene: DiagramScene) -> None:
        self.signature = None  # whoever calls sync outside a reconcile: the next one re-syncs
        state = scene.state_model(self.element_id)
        rect = scene.state_rect(self.element_id)
        self._size = (rect.width(), rect.height())
        self._pixel_zoom = scene.pixel_zoom
        self._bound()
        closed = state.collapsed and state.is_composite
        self._composite = state.is_composite and not closed
        self._collapsed = sum(1 for _ in state.walk()) - 1 if closed else 0
        self._fills = color_fills(state.color)
        self._initial = scene.is_initial(self.element_id)
        self._actions = [action_text(a) for a in state.actions]
        self._include = scene.include_preview(self.element_id) if state.is_include else None
        self.setPos(rect.topLeft())
        self.setZValue(scene.depth(self.element_id) * 10.0)
        self.setToolTip(self._tooltip())
        self.update()

    def _tooltip(self) -> str:
        lines = [self.element_id]
        if self._collapsed:
            lines.append(f"collapsed: {self._collapsed} states inside (double-click opens it)")
        if self._actions:
            lines.append("actions: " + ", ".join(self._actions))
        if self._include is not None:
            lines.append(f"reuses {self._include.src}" + (
                f" ({self._include.error})" if self._include.error else
                " (read only here: double-click to open it)"))
        return "\n".join(lines) + marks_text(self.marks)

    def set_marks(self, marks: tuple) -> None:
        if marks != self.marks:
            self.marks = marks
            self.setToolTip(self._tooltip())
            self.update()

    def box(self) -> QRectF:
        return QRectF(0, 0, *self._size)

    def title_rect(self) -> QRectF:
        return QRectF(0, 0, self._size[0], TITLE_H)

    def handle_rect(self) -> QRectF:
        w, h = self._size
        return QRectF(w - HANDLE, h - HANDLE, HANDLE, HANDLE)

    def _bound(self) -> None:
        # room for the pen and, on the left, the initial-state marker
        self._set_extent(self.box().adjusted(-34, -3, 3, 3))

    def shape(self) -> QPainterPath:
        path = QPainterPath()
        path.addRect(self.box().adjusted(-1, -1, 1, 1))
        return path

    def in_border_band(self, local: QPointF, zoom: float = 1.0) -> bool:
        """Whether ``local`` is on the edge band where a drag draws a transition: a few screen
        pixels at ``zoom``, none when zoomed far out (Shift or the Transition tool then)."""
        if zoom < BAND_MIN_ZOOM:
            return False
        band = min(BORDER_BAND, BAND_PX / zoom)
        inner = self.box().adjusted(band, band, -band, -band)
        return self.box().contains(local) and not inner.contains(local)

    def _zoom(self) -> float:
        scene = self.scene()
        views = scene.views() if scene is not None else []
        return views[0].transform().m11() if views else 1.0

    def on_handle(self, local: QPointF) -> bool:
        return self._composite and self.handle_rect().adjusted(-3, -3, 3, 3).contains(local)

    # ---- painting ------------------------------------------------------------------------

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        lod = QStyleOptionGraphicsItem.levelOfDetailFromTransform(painter.worldTransform())
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, lod >= FAR_OUT)
        box = self.box()
        selected = self.isSelected()
        active = self.run_mark == "active"
        border = SELECTED if selected else ACTIVE if active else STATE_PEN
        state_fill, composite_fill, title_fill = self._fills or (STATE_FILL, COMPOSITE_FILL,
                                                                 TITLE_FILL)
        if lod < SIMPLE_BELOW:
            # a design seen whole: a box a few pixels wide, its text would be a smudge
            border, fill, bar = self.simple_style()
            painter.setPen(QPen(border, 0))
            painter.setBrush(fill)
            painter.drawRect(box)
            if bar is not None:
                painter.fillRect(self.title_rect(), bar)
            return
        # the active leaf: a green box with a thick border; the active states around it: a
        # dashed green border only, so the leaf stands out (and both differ from the orange
        # of the selection)
        leaf = active and self.run_leaf
        pen = QPen(border, 3.0 if leaf else 2.4 if selected or active else 1.4)
        if active and not leaf and not selected:
            pen = QPen(ACTIVE, 2.0, Qt.PenStyle.DashLine)
        painter.setPen(pen)
        if self._include is not None:
            self._paint_include(painter, box, pen, leaf)
        elif self._composite:
            painter.setBrush(ACTIVE_FILL if leaf else composite_fill)
            painter.drawRoundedRect(box, 8, 8)
            title = QPainterPath()
            title.addRoundedRect(self.title_rect(), 8, 8)
            painter.fillPath(title, title_fill)
            painter.drawLine(QPointF(0, TITLE_H), QPointF(box.width(), TITLE_H))
            # resize handle: three short diagonal strokes in the corner
            painter.setPen(QPen(STATE_PEN, 1))
            w, h = self._size
            for d in (3.0, 6.0, 9.0):
                painter.drawLine(QPointF(w - d, h - 2), QPointF(w - 2, h - d))
        elif self._collapsed:
            # a closed container: a box with a second border inside (more is in there)
            painter.setBrush(ACTIVE_FILL if active else composite_fill)
            painter.drawRoundedRect(box, 8, 8)
            title = QPainterPath()
            title.addRoundedRect(self.title_rect(), 8, 8)
            painter.fillPath(title, title_fill)
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawRoundedRect(box.adjusted(3.5, 3.5, -3.5, -3.5), 6, 6)
        else:
            painter.setBrush(ACTIVE_FILL if active else state_fill)
            painter.drawRoundedRect(box, 10, 10)
        painter.setPen(text_on(title_fill if self._composite or self._collapsed
                               else state_fill))
        painter.setFont(TITLE_FONT)
        title_box = self.title_rect().adjusted(8, 0, -8, 0)
        if self._composite and self._actions:
            # the id on the left, the container's own actions after it in what room is left
            # (cut with an ellipsis: a narrow container's title and actions never overlap)
            name = elided_title(self.element_id, title_box.width() * 0.6)
            painter.drawText(title_box,
                             Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignLeft, name)
            used = title_width(name) + 12
            self._title_rest = title_box.adjusted(used, 0, 0, 0)
        else:
            name = elided_title(self.element_id, title_box.width())
            painter.drawText(title_box, Qt.AlignmentFlag.AlignCenter, name)
        if self._initial:
            self._paint_initial_marker(painter)
        colour = worst_mark(self.marks) if self.marks else None
        if colour is not None:
            paint_badge(painter, QPointF(box.width() - 10, TITLE_H / 2), colour)
        if self.drop_mark:
            painter.setPen(QPen(SELECTED, 3.0, Qt.PenStyle.DashLine))
            painter.setBrush(DROP_FILL)
            painter.drawRoundedRect(box.adjusted(2, 2, -2, -2), 8, 8)
        if lod < FAR_OUT / 2:
            return  # action lines would be unreadable
        painter.setFont(SMALL_FONT)
        painter.setPen(ACTION_TEXT if self._fills is None else text_on(state_fill))
        lines = _action_lines(self._actions)
        if self._collapsed:
            lines = _collapsed_lines(self._actions, self._collapsed)
        if lines and not self._composite:
            y = TITLE_H - 4
            for line in lines:
                painter.drawText(QRectF(8, y, box.width() - 16, ACTION_H),
                                 Qt.AlignmentFlag.AlignCenter, line)
                y += ACTION_H
        elif lines:
            # a container lists its own actions in its title bar, after the id
            rest = self._title_rest
            text = QFontMetricsF(SMALL_FONT).elidedText(
                ", ".join(self._actions), Qt.TextElideMode.ElideRight, rest.width())
            painter.drawText(rest, Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignRight,
                             text)

    def simple_style(self) -> tuple[QColor, QColor, QColor | None]:
        """(border, fill, title bar fill or None) of the plain box a design seen whole shows
        (the scene draws many of them at once far out)."""
        active = self.run_mark == "active"
        border = SELECTED if self.isSelected() else ACTIVE if active else STATE_PEN
        state_fill, composite_fill, title_fill = self._fills or (STATE_FILL, COMPOSITE_FILL,
                                                                 TITLE_FILL)
        if active:
            return border, ACTIVE_FILL, title_fill if self._composite else None
        if self._composite:
            return border, composite_fill, title_fill
        return border, state_fill, None

    def _paint_include(self, painter: QPainter, box: QRectF, pen: QPen, active: bool) -> None:
        """A composite drawn from another file: a dashed border, a hatched body and the
        sub-design's states in miniature, none of which can be selected here."""
        include = self._include
        assert include is not None
        pen.setStyle(Qt.PenStyle.DashLine)
        painter.setPen(pen)
        painter.setBrush(ACTIVE_FILL if active else INCLUDE_FILL)
        painter.drawRoundedRect(box, 8, 8)
        title = QPainterPath()
        title.addRoundedRect(self.title_rect(), 8, 8)
        painter.fillPath(title, TITLE_FILL)
        body = box.adjusted(6, TITLE_H + ACTION_H + 4, -6, -6)
        painter.setPen(QPen(ACTION_TEXT, 1))
        painter.setFont(SMALL_FONT)
        painter.drawText(QRectF(8, TITLE_H, box.width() - 16, ACTION_H),
                         Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter,
                         f"\u2197 {include.src}" + (f": {include.error}" if include.error
                                                   else "  (read only)"))
        if include.error or body.height() < 10:
            return
        side = min(body.width(), body.height())
        area = QRectF(body.center().x() - body.width() / 2, body.top(), body.width(), side)
        scale_x, scale_y = area.width(), side

        def rect_of(b) -> QRectF:
            return QRectF(area.left() + b.x * scale_x, area.top() + b.y * scale_y,
                          max(b.w * scale_x, 6.0), max(b.h * scale_y, 6.0))

        rects = {b.id: rect_of(b) for b in include.boxes}
        painter.setPen(QPen(INCLUDE_EDGE, 1))
        for source, target in include.arrows:
            painter.drawLine(rects[source].center(), rects[target].center())
        for b in include.boxes:
            r = rects[b.id]
            painter.setPen(QPen(INCLUDE_EDGE, 1.6 if b.initial else 1))
            painter.setBrush(INCLUDE_STATE)
            painter.drawRoundedRect(r, 4, 4)
            painter.setPen(ACTION_TEXT)
            painter.drawText(r, Qt.AlignmentFlag.AlignCenter, b.id)

    def _paint_initial_marker(self, painter: QPainter) -> None:
        y = min(TITLE_H / 2, self._size[1] / 2) if self._composite else self._size[1] / 2
        painter.setPen(QPen(TEXT, 1.6))
        painter.setBrush(TEXT)
        painter.drawEllipse(QPointF(-26, y), 5, 5)
        painter.drawLine(QPointF(-21, y), QPointF(-4, y))
        painter.drawPolygon(QPolygonF([QPointF(-1, y), QPointF(-8, y - 4), QPointF(-8, y + 4)]))

    # ---- interaction: the scene handles gestures, the item only reports ------------------

    def hoverMoveEvent(self, event) -> None:
        local = event.pos()
        if self.on_handle(local):
            self.setCursor(Qt.CursorShape.SizeFDiagCursor)
        elif self.in_border_band(local, self._zoom()):
            self.setCursor(Qt.CursorShape.CrossCursor)
        else:
            self.unsetCursor()
        super().hoverMoveEvent(event)


ARGUMENTS_SHOWN = 48
"""An action line longer than this many characters is cut (its tooltip has it whole)."""


def action_text(action, limit: int | None = None) -> str:
    """``GoToPose(x=robot.ball.x, speed=0.5)``: an action with the arguments the design gives
    (SPEC section 8.2); just the id without any. Cut to ``limit`` characters with an
    ellipsis."""
    if not action.params:
        return action.id
    text = f"{action.id}({', '.join(f'{p.name}={p.expr}' for p in action.params)})"
    if limit is not None and len(text) > limit:
        text = text[:limit - 2] + "\u2026)"
    return text


def _action_lines(actions: list[str]) -> list[str]:
    actions = [a if len(a) <= ARGUMENTS_SHOWN else a[:ARGUMENTS_SHOWN - 2] + "\u2026)"
               for a in actions]
    if len(actions) <= MAX_ACTION_LINES:
        return actions
    return actions[:MAX_ACTION_LINES - 1] + [f"+{len(actions) - MAX_ACTION_LINES + 1} more"]


def _collapsed_lines(actions: list[str], inside: int) -> list[str]:
    shown = _action_lines(actions)[:MAX_ACTION_LINES - 1]
    return shown + [f"\u25b8 {inside} state{'s' if inside != 1 else ''} inside"]


def collapsed_size(state) -> tuple[float, float]:
    """Size of a collapsed composite's box: its id, its own actions, a line saying how many
    states it hides."""
    title = QFontMetricsF(TITLE_FONT)
    small = QFontMetricsF(SMALL_FONT)
    lines = _collapsed_lines([action_text(a) for a in state.actions],
                             sum(1 for _ in state.walk()) - 1)
    width = max([title.horizontalAdvance(state.id) + 36]
                + [small.horizontalAdvance(line) + 28 for line in lines] + [STATE_MIN_W])
    return snap(width + GRID / 2), TITLE_H + 12 + ACTION_H * len(lines)


def color_fills(color: str | None) -> tuple[QColor, QColor, QColor] | None:
    """The fills a state of colour ``color`` is drawn with: (body of a plain state, body of
    a container, title bar); a container's body is paler so its children stand out."""
    if color is None:
        return None
    base = QColor(color)
    pale = QColor(base)
    pale.setAlphaF(0.35)
    return base, pale, base.darker(112)


def text_on(fill: QColor) -> QColor:
    """Dark text on a light fill, white on a dark one."""
    return TEXT if fill.lightnessF() > 0.45 or fill.alphaF() < 0.5 else QColor("white")


@functools.lru_cache(maxsize=1 << 16)
def title_width(text: str) -> float:
    """The width of ``text`` in a state's title font (measured once per text: a re-layout
    of a big design measured every state's text again)."""
    return QFontMetricsF(TITLE_FONT).horizontalAdvance(text)


@functools.lru_cache(maxsize=1 << 16)
def small_width(text: str) -> float:
    """The width of ``text`` in the font of actions and arrow labels (measured once)."""
    return QFontMetricsF(SMALL_FONT).horizontalAdvance(text)


@functools.cache
def _title_metrics() -> QFontMetricsF:
    return QFontMetricsF(TITLE_FONT)


@functools.lru_cache(maxsize=1 << 16)
def elided_title(text: str, width: float) -> str:
    """``text`` cut with an ellipsis to ``width`` in a state's title font (worked out once per
    text and width: the first paint of a big design cut every title)."""
    return _title_metrics().elidedText(text, Qt.TextElideMode.ElideRight, width)


@functools.cache
def small_height() -> float:
    return QFontMetricsF(SMALL_FONT).height()


def state_size(state, metrics: QFontMetricsF | None = None) -> tuple[float, float]:
    """Size of an atomic state's box: wide enough for its id and actions."""
    if state.is_include:
        return INCLUDE_SIZE  # the sub-design in miniature (its own file says what is in it)
    lines = _action_lines([action_text(a) for a in state.actions])
    title = metrics.horizontalAdvance(state.id) if metrics else title_width(state.id)
    width = max([title + 28] + [small_width(line) + 24 for line in lines] + [STATE_MIN_W])
    height = TITLE_H + 8 + ACTION_H * len(lines) if lines else TITLE_H + 14
    return snap(width + GRID / 2), height


SELECTED_LIFT = 100000.0
OVER_STATES = 50000.0
"""The z value of an arrow whose label no place along it keeps clear of the states."""
"""Added to a selected arrow's z value: the one being edited is never hidden."""


class TransitionItem(WholePixelItem):
    """A transition's arrow with its label ``id (priority)``; self-transitions are loops."""

    # PySide6's stubs lack QGraphicsItem.UserType (an int, 65536, at run time)
    Type = QGraphicsItem.UserType + 2  # type: ignore[attr-defined]

    def __init__(self, transition_id: str) -> None:
        super().__init__()
        self.element_id = transition_id
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable)
        self.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        # drawn under the states of their own depth (an arrow crossing an unrelated state
        # goes behind it, as in FlexBE and Groot) but over the containers they run inside;
        # a selected arrow comes to the front (see sync and itemChange)
        self._base_z = -5.0
        self._lifted = False
        self.setZValue(self._base_z)
        self._path = QPainterPath()
        self._arrow = QPolygonF()
        self._label = ""
        self._label_rect = QRectF()
        self._label_home = QRectF()
        """The label's place in the middle of the arrow, before the search for a free one."""
        self._searches_label = False
        self._home_z = -5.0
        self._targetless = False
        self._shape: QPainterPath | None = None
        self._line: QLineF | None = None
        """Set when the arrow is straight: painted as a line, far cheaper than a path."""
        self._shapes: dict[tuple, ArrowShape] = {}
        """The arrow's last two shapes by the boxes of its ends (see :meth:`sync`)."""
        self._wavy: QPainterPath | None = None
        """The arrow's curve as a wavy line (an error on it), made on first paint."""
        self.signature: tuple | None = None
        self.marks: tuple = ()
        """The diagnostics about this transition (the scene sets them): colour, dashes, a
        badge on the label, and the tooltip."""
        self._tip = ""
        self.run_mark: str | bool | None = None
        """While a run is shown: ``"taken"``, or the value its condition had (True/False)."""

    def type(self) -> int:
        return self.Type

    def label_rect(self) -> QRectF:
        """The label's box in scene coordinates."""
        return self._label_rect.translated(self.pos())

    def path(self) -> QPainterPath:
        """The arrow's curve in scene coordinates."""
        return self._path.translated(self.pos())

    def sync(self, scene: DiagramScene) -> None:
        self.signature = None  # as for states: only a reconcile vouches for the signature
        source, transition, priority, lane, lanes = scene.transition_info(self.element_id)
        # an end hidden in a collapsed composite is drawn on that box
        source_id = scene.shown_id(source.id)
        depth = scene.depth(source_id)
        if transition.target is not None and scene.has_state(transition.target):
            depth = max(depth, scene.depth(scene.shown_id(transition.target)))
        self._base_z = self._home_z = depth * 10.0 - 5.0
        self.setZValue(self._base_z + (SELECTED_LIFT if self._lifted else 0.0))
        self.setPos(0.0, 0.0)  # the geometry below is in scene coordinates
        self._label = scene.arrow_label(transition, priority)
        dangling = transition.target is not None and not scene.has_state(transition.target)
        self._targetless = transition.target is None or dangling
        a = scene.state_rect(source_id)
        target = None if self._targetless else scene.shown_id(transition.target or "")
        b = scene.state_rect(target) if target is not None else None
        waypoints = (scene.route_of(self.element_id, a, b)
                     if b is not None and target != source_id
                     and not (a.contains(b) or b.contains(a)) else None)
        if waypoints and b is not None:
            shape = self._routed(a, b, waypoints)  # (routes are few: drawn afresh)
        else:
            # an undo or a redo puts the ends back where they were: the arrow drawn for those
            # boxes is kept (the last two), not computed again
            key = (a.getRect(), None if b is None else b.getRect(), target == source_id,
                   lane, lanes, source_id < (target or ""))
            kept = self._shapes.pop(key, None)
            shape = kept if kept is not None else _arrow_shape(
                a, b, target == source_id, lane, lanes, source_id < (target or ""))
            self._shapes[key] = shape
            if len(self._shapes) > 2:
                del self._shapes[next(iter(self._shapes))]
        path, self._line, label_at, arrow, loop = shape
        self._path = path
        self._wavy = None
        self._arrow = arrow if not self._targetless else QPolygonF()
        w = small_width(self._label) + 8
        h = small_height() + 2
        self._label_rect = QRectF(label_at.x() - w / 2, label_at.y() - h / 2, w, h)
        self._label_home = QRectF(self._label_rect)
        scene.set_label_home(self.element_id, self._label_rect)
        self._searches_label = not loop
        if not scene.label_later(self.element_id):  # (a loop's spot too: it is in the order)
            self._find_label_place(scene)
            scene.set_label_spot(self.element_id, self._label_rect)
        # the hit shape (a stroke around the path) is built on first use: most arrows of a big
        # design are never hovered or clicked
        self._shape = None
        self._pixel_zoom = scene.pixel_zoom
        self._bound()
        self._tip = (f"{transition.id}: {transition.cond or '(always)'}"
                     + ("\n(no target)" if transition.target is None else
                        f"\n(target {transition.target!r} does not exist)" if dangling
                        else ""))
        self.setToolTip(self._tip + marks_text(self.marks))
        self.update()

    @staticmethod
    def _routed(a: QRectF, b: QRectF, waypoints: list[QPointF]) -> ArrowShape:
        """The arrow routed around the states in its way: a smooth curve through the
        waypoints, leaving and meeting the boxes towards the nearest one."""
        start, end = _clip(a, waypoints[0]), _clip(b, waypoints[-1])
        path = QPainterPath()
        path.moveTo(start)
        pieces = smooth([(p.x(), p.y()) for p in (start, *waypoints, end)])
        for c1, c2, p in pieces:
            path.cubicTo(QPointF(*c1), QPointF(*c2), QPointF(*p))
        tangent_from = QPointF(*pieces[-1][1])
        if QLineF(tangent_from, end).length() < 1.0:
            tangent_from = waypoints[-1]
        return path, None, path.pointAtPercent(0.5), _arrow_head(tangent_from, end), False

    def place_label(self, scene: DiagramScene) -> None:
        """Put the label where no state or other label is in its way (a big batch of arrows
        is drawn with every label at its home spot, and the scene calls this afterwards)."""
        self._label_rect = QRectF(self._label_home)
        self._base_z = self._home_z
        self.setZValue(self._base_z + (SELECTED_LIFT if self._lifted else 0.0))
        self._find_label_place(scene)
        scene.set_label_spot(self.element_id, self.label_rect())
        self._bound()
        self.update()

    def _find_label_place(self, scene: DiagramScene) -> None:
        if not self._searches_label:
            return
        # the label goes to the first place along the arrow where no state covers it and
        # no other label or container title is in the way; a place that is only crowded
        # beats one under a state; with no readable place at all (a short arrow, from a
        # child to its own container...) the arrow is drawn over the states instead
        offset = self.pos()  # (an arrow shifted since it was drawn: its geometry is local)
        w, h = self._label_home.width(), self._label_home.height()
        readable: list[QRectF] = []
        for rect in self._label_places(self._path, w, h):
            at = rect.translated(offset)
            if scene.label_hidden(at, self._base_z):
                continue
            if not scene.label_crowded(at, self.element_id):
                readable.insert(0, rect)
                break
            readable.append(rect)
        if readable:
            self._label_rect = readable[0]
        else:
            self._base_z = OVER_STATES
            self.setZValue(self._base_z + (SELECTED_LIFT if self._lifted else 0.0))

    def _bound(self) -> None:
        # (room for a problem badge on the label's corner)
        self._set_extent(self._path.boundingRect().united(self._label_rect).united(
            self._arrow.boundingRect()).adjusted(-8, -8, 8, 8))

    def set_marks(self, marks: tuple) -> None:
        if marks != self.marks:
            self.marks = marks
            self.setToolTip(self._tip + marks_text(marks))
            self.update()

    def simple_style(self) -> tuple[QColor, QLineF | QPainterPath]:
        """(colour, its line or else its path, in item coordinates) of the plain line a
        design seen whole shows (the scene draws many of them at once far out)."""
        taken = self.run_mark == "taken"
        color = SELECTED if self.isSelected() else ACTIVE if taken else \
            (self.marks and worst_mark(self.marks)) or EDGE
        return color, self._line if self._line is not None else self._path

    def _label_places(self, path: QPainterPath, w: float, h: float):
        """The label's middle place first, then others along the arrow."""
        yield QRectF(self._label_rect)
        for t in (0.3, 0.7, 0.18, 0.82, 0.4, 0.6):
            at = path.pointAtPercent(t)
            yield QRectF(at.x() - w / 2, at.y() - h / 2, w, h)

    def shift(self, dx: float, dy: float) -> None:
        """Move the whole arrow by (dx, dy): both its ends moved by that much (the drawing
        is not redone; ``sync`` draws it afresh at the origin)."""
        self.moveBy(dx, dy)

    def set_lifted(self, lifted: bool) -> None:
        """Drawn over everything while selected (the scene calls this on selection changes:
        an itemChange override would be called from C++ for every move of every arrow)."""
        self._lifted = lifted
        self.setZValue(self._base_z + (SELECTED_LIFT if lifted else 0.0))

    def shape(self) -> QPainterPath:
        if self._shape is None:
            stroker = QPainterPathStroker()
            stroker.setWidth(10)
            shape = stroker.createStroke(self._path)
            shape.addRect(self._label_rect)
            shape.addPolygon(self._arrow)
            self._shape = shape
        return self._shape

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        # antialiasing an arrow costs ~0.2 ms in the raster engine: long ones (rare in hand-made
        # designs) and all of them when zoomed far out (a big design seen whole) are aliased
        lod = QStyleOptionGraphicsItem.levelOfDetailFromTransform(painter.worldTransform())
        extent = max(self._bounds.width(), self._bounds.height()) * lod
        painter.setRenderHint(QPainter.RenderHint.Antialiasing,
                              extent < LONG_EDGE_PX and lod >= FAR_OUT)
        taken = self.run_mark == "taken"
        marks = self.marks  # (none until the design is checked, after its first paint)
        problem = worst_mark(marks) if marks else None
        color = SELECTED if self.isSelected() else ACTIVE if taken else problem or EDGE
        never = bool(marks) and any(d.code in DASHED_CODES for d in marks)
        if lod < SIMPLE_BELOW:
            # a design seen whole: the line only (no head, no label), one pixel wide
            painter.setPen(QPen(color, 0))
            if self._line is not None:
                painter.drawLine(self._line)
            else:
                painter.drawPath(self._path)
            return
        pen = QPen(color, 2.2 if self.isSelected() or taken else 1.8 if problem else 1.3)
        if self._targetless:
            pen.setStyle(Qt.PenStyle.DashLine)
        elif never:
            pen.setStyle(Qt.PenStyle.DotLine)  # it can never be taken
        painter.setPen(pen)
        painter.setBrush(Qt.BrushStyle.NoBrush)
        if problem is ERROR_MARK and not self.isSelected() and lod >= FAR_OUT:
            # an error: a wavy line as under a misspelt word, not only a colour
            if self._wavy is None:
                self._wavy = wavy(self._path, end_gap=ARROW_SIZE)
            painter.drawPath(self._wavy)
        elif self._line is not None:
            painter.drawLine(self._line)
        else:
            painter.drawPath(self._path)
        painter.setBrush(color)
        if self._targetless:
            end = self._path.currentPosition()
            painter.drawEllipse(end, 3.5, 3.5)
        else:
            painter.setPen(QPen(color, 1))
            painter.drawPolygon(self._arrow)
        if lod < FAR_OUT / 2:
            return  # labels would be a few pixels high: unreadable
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(QBrush(LABEL_BACKGROUNDS.get(self.run_mark, LABEL_BG)))
        painter.drawRoundedRect(self._label_rect, 3, 3)
        painter.setPen(color if self.isSelected() else TEXT)
        painter.setFont(SMALL_FONT)
        painter.drawText(self._label_rect, Qt.AlignmentFlag.AlignCenter, self._label)
        label = self._label_rect
        if problem is not None:
            paint_badge(painter, QPointF(label.right(), label.top()), problem)
        elif any(d.code in OVERLAP_CODES for d in self.marks):
            painter.setPen(Qt.PenStyle.NoPen)
            painter.setBrush(WARNING_MARK)
            painter.drawEllipse(QPointF(label.left(), label.center().y()), 3.5, 3.5)


# ---- transition geometry -----------------------------------------------------------------


ArrowShape = tuple[QPainterPath, QLineF | None, QPointF, QPolygonF, bool]
"""(path, its line when straight, the label's home, the arrowhead, whether it is a loop)."""


def _arrow_shape(a: QRectF, b: QRectF | None, loop: bool, lane: int, lanes: int,
                 forward: bool) -> ArrowShape:
    """The arrow from box ``a`` to box ``b`` (None: a stub without a target; ``loop``: a
    transition to its own state) in lane ``lane`` of ``lanes``."""
    if loop:
        path, end, tangent_from, label_at = _loop(a, lane)
        return path, None, label_at, _arrow_head(tangent_from, end), True
    start, end, ctrl = _stub(a, lane) if b is None else _edge(a, b, lane, lanes, forward)
    path = QPainterPath()
    path.moveTo(start)
    straight = QLineF(start, end)
    line = None
    if QLineF(straight.center(), ctrl).length() < 0.5:
        path.lineTo(end)
        line = straight
    else:
        path.quadTo(ctrl, end)
    label_at = start * 0.25 + ctrl * 0.5 + end * 0.25
    return path, line, label_at, _arrow_head(ctrl, end), False


def _clip(rect: QRectF, towards: QPointF) -> QPointF:
    """Where the ray from the rect's centre towards ``towards`` leaves the rect."""
    c = rect.center()
    dx, dy = towards.x() - c.x(), towards.y() - c.y()
    if dx == 0 and dy == 0:
        return QPointF(c.x(), rect.top())
    tx = (rect.width() / 2) / abs(dx) if dx else math.inf
    ty = (rect.height() / 2) / abs(dy) if dy else math.inf
    t = min(tx, ty)
    return QPointF(c.x() + dx * t, c.y() + dy * t)


def _edge(a: QRectF, b: QRectF, lane: int, lanes: int, forward: bool
          ) -> tuple[QPointF, QPointF, QPointF]:
    if b.contains(a) or a.contains(b):
        return _nested_edge(a, b, lane, lanes)
    ca, cb = a.center(), b.center()
    # a perpendicular that is the same for A->B and B->A, so opposite arrows separate
    first, second = (ca, cb) if forward else (cb, ca)
    dx, dy = second.x() - first.x(), second.y() - first.y()
    length = math.hypot(dx, dy) or 1.0
    nx, ny = -dy / length, dx / length
    offset = (lane - (lanes - 1) / 2) * LANE
    mid = QPointF((ca.x() + cb.x()) / 2, (ca.y() + cb.y()) / 2)
    # the curve's apex sits at `offset` from the straight line: the control point at twice it
    ctrl = QPointF(mid.x() + nx * offset * 2, mid.y() + ny * offset * 2)
    # the part of the centre-to-centre curve between the boxes: where it leaves the source
    # and where it meets the target (clipping each box towards the control point instead
    # turned the head around when the control point fell inside a large target box)
    if offset == 0:
        return _clip(a, cb), _clip(b, ca), mid  # a straight line: clipping is exact
    t0 = _leaves(a, ca, ctrl, cb, forward=True)
    t1 = _leaves(b, ca, ctrl, cb, forward=False)
    if t0 is None or t1 is None or t1 <= t0:  # the boxes overlap: the old way
        return _clip(a, ctrl), _clip(b, ctrl), ctrl
    return _quad(ca, ctrl, cb, t0), _quad(ca, ctrl, cb, t1), _blossom(ca, ctrl, cb, t0, t1)


def _quad(p0: QPointF, p1: QPointF, p2: QPointF, t: float) -> QPointF:
    u = 1.0 - t
    return p0 * (u * u) + p1 * (2 * u * t) + p2 * (t * t)


def _blossom(p0: QPointF, p1: QPointF, p2: QPointF, t0: float, t1: float) -> QPointF:
    """The control point of the piece [t0, t1] of a quadratic curve."""
    return (p0 * ((1 - t0) * (1 - t1)) + p1 * ((1 - t0) * t1 + t0 * (1 - t1))
            + p2 * (t0 * t1))


def _leaves(rect: QRectF, p0: QPointF, p1: QPointF, p2: QPointF, forward: bool
            ) -> float | None:
    """The parameter where the curve, from its start (``forward``) or from its end, first
    crosses the border of ``rect`` (the curve starts, or ends, inside it); None if it never
    does. Solved per side: each coordinate of the curve is a quadratic in t."""
    found: list[float] = []
    edges = ((0, rect.left()), (0, rect.right()), (1, rect.top()), (1, rect.bottom()))
    xs = (p0.x(), p1.x(), p2.x())
    ys = (p0.y(), p1.y(), p2.y())
    for axis, at in edges:
        c0, c1, c2 = xs if axis == 0 else ys
        a, b, c = c0 - 2 * c1 + c2, 2 * (c1 - c0), c0 - at
        if abs(a) < 1e-9:
            roots = [-c / b] if abs(b) > 1e-12 else []
        else:
            disc = b * b - 4 * a * c
            if disc < 0:
                continue
            root = math.sqrt(disc)
            roots = [(-b - root) / (2 * a), (-b + root) / (2 * a)]
        for t in roots:
            if 0.0 <= t <= 1.0:
                u = 1.0 - t
                ox, oy = (ys, xs) if axis == 0 else (xs, ys)
                other = ox[0] * u * u + ox[1] * 2 * u * t + ox[2] * t * t
                low, high = ((rect.top(), rect.bottom()) if axis == 0
                             else (rect.left(), rect.right()))
                if low - 1e-6 <= other <= high + 1e-6:
                    found.append(t)
    if not found:
        return None
    return min(found) if forward else max(found)


def _nested_edge(a: QRectF, b: QRectF, lane: int, lanes: int
                 ) -> tuple[QPointF, QPointF, QPointF]:
    """A straight arrow between a state and the container around it (either way): across the
    narrowest gap between the inner box and the outer box's border, not through the siblings
    the line between their centres would cross."""
    inner, outer = (a, b) if b.contains(a) else (b, a)
    offset = (lane - (lanes - 1) / 2) * LANE
    cx, cy = inner.center().x() + offset, inner.center().y() + offset
    gaps = [(outer.right() - inner.right(), QPointF(inner.right(), cy), QPointF(outer.right(), cy)),
            (inner.left() - outer.left(), QPointF(inner.left(), cy), QPointF(outer.left(), cy)),
            (outer.bottom() - inner.bottom(), QPointF(cx, inner.bottom()),
             QPointF(cx, outer.bottom())),
            (inner.top() - outer.top() - TITLE_H, QPointF(cx, inner.top()),
             QPointF(cx, outer.top() + TITLE_H))]
    _, near, far = min(gaps, key=lambda g: g[0])
    start, end = (near, far) if inner is a else (far, near)
    return start, end, QPointF((start.x() + end.x()) / 2, (start.y() + end.y()) / 2)


def _loop(a: QRectF, lane: int) -> tuple[QPainterPath, QPointF, QPointF, QPointF]:
    """A self-transition: a loop over the top-right corner, parallel loops nested."""
    reach = 52.0 + 24.0 * lane
    start = QPointF(a.right() - 34.0, a.top())
    end = QPointF(a.right(), a.top() + min(20.0, a.height() / 2))
    c1 = QPointF(start.x() + 4.0, start.y() - reach)
    c2 = QPointF(end.x() + reach, end.y() - 4.0)
    path = QPainterPath()
    path.moveTo(start)
    path.cubicTo(c1, c2, end)
    label_at = path.pointAtPercent(0.5) + QPointF(14, -10)
    return path, end, c2, label_at


def _stub(a: QRectF, lane: int) -> tuple[QPointF, QPointF, QPointF]:
    """A targetless transition: a short dashed stub out of the bottom-right corner."""
    start = QPointF(a.right() - 10.0 - lane * 14.0, a.bottom())
    end = QPointF(start.x() + 26.0, start.y() + 34.0 + lane * 6.0)
    ctrl = QPointF((start.x() + end.x()) / 2, (start.y() + end.y()) / 2)
    return start, end, ctrl


WAVE_LENGTH = 9.0
WAVE_HEIGHT = 2.6
ARROW_SIZE = 10.0


def wavy(path: QPainterPath, wave: float = WAVE_LENGTH, height: float = WAVE_HEIGHT,
         end_gap: float = 0.0) -> QPainterPath:
    """``path`` drawn as a wave of about ``wave`` long and ``height`` high on either side,
    a whole number of waves so both ends stay on the curve; the last ``end_gap`` (under the
    arrow head) is straight."""
    length = path.length()
    out = QPainterPath(path.pointAtPercent(0.0))
    waved = max(0.0, length - end_gap)
    if waved < wave:
        return QPainterPath(path)
    waves = max(1, round(waved / wave))
    steps = waves * 8  # eight points a wave: smooth at the size arrows are drawn
    for i in range(1, steps + 1):
        along = waved * i / steps
        t = path.percentAtLength(along)
        at = path.pointAtPercent(t)
        angle = math.radians(path.angleAtPercent(t))
        side = height * math.sin(2.0 * math.pi * i / 8)
        # the normal of the direction (cos a, -sin a) in the canvas's y-down coordinates
        out.lineTo(at.x() + math.sin(angle) * side, at.y() + math.cos(angle) * side)
    if end_gap > 0.0:
        out.lineTo(path.pointAtPercent(1.0))
    return out


def _arrow_head(tail: QPointF, tip: QPointF, size: float = ARROW_SIZE) -> QPolygonF:
    dx, dy = tip.x() - tail.x(), tip.y() - tail.y()
    length = math.hypot(dx, dy) or 1.0
    ux, uy = dx / length, dy / length
    base = QPointF(tip.x() - ux * size, tip.y() - uy * size)
    left = QPointF(base.x() - uy * size * 0.45, base.y() + ux * size * 0.45)
    right = QPointF(base.x() + uy * size * 0.45, base.y() - ux * size * 0.45)
    return QPolygonF([tip, left, right])
