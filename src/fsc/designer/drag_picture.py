"""The picture a drag of many states moves instead of the states themselves.

Moving a thousand items on every mouse step re-indexes each one and paints every box whose
place on the screen changed; one picture of them moves for the price of one blit. The
picture is taken on the first step, of what the view shows, and the dragged items are made
transparent meanwhile. Those the picture lacks a part of (cut by the view's edge, or outside
the view) move as themselves once a step would show that part (a picture of the visible part
alone showed nothing where they should come in). Release, Escape or a refused drop puts
every item where the scene says and makes it opaque again.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import QPoint, QPointF, QRect, QRectF, Qt
from PySide6.QtGui import QPainter, QPixmap, QRegion
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsPixmapItem,
    QGraphicsScene,
    QGraphicsView,
    QWidget,
)

from fsc.designer.items import WholePixelItem

if TYPE_CHECKING:
    from fsc.designer.items import StateItem, TransitionItem
    from fsc.designer.scene import DiagramScene

BOUNDS = Qt.ItemSelectionMode.IntersectsItemBoundingRect
NO_CONTENTS = QGraphicsItem.GraphicsItemFlag.ItemHasNoContents
PICTURE_Z = 1e7
"""Over everything the canvas shows while the states are dragged."""
LIVE_UNCACHED = 60
"""At most this many arrows without a cached picture move as themselves during one drag:
each is painted again on every step (zoomed in, the long arrows of a big design do not fit
Qt's pixmap cache); beyond them an arrow coming into view shows only the part pictured."""


def _extent(item: QGraphicsItem) -> QRectF:
    """Where ``item`` draws in the scene (a state or an arrow says so itself)."""
    return item.extent() if isinstance(item, WholePixelItem) else item.sceneBoundingRect()


def _gap(rect: QRectF, seen: QRectF) -> float:
    """How far ``rect`` must move along one axis at least before it meets ``seen``."""
    return max(seen.left() - rect.right(), rect.left() - seen.right(),
               seen.top() - rect.bottom(), rect.top() - seen.bottom(), 0.0)


class DragPicture:
    """The picture of dragged states (``members``) and the arrows among them (``inside``),
    taken as the scene's first view shows them."""

    def __init__(self, scene: DiagramScene, members: set[str], inside: set[str]) -> None:
        self.scene = scene
        self.members = set(members)
        view = scene.views()[0]
        self.view = view
        viewport = view.viewport()
        self.seen = view.mapToScene(viewport.rect()).boundingRect()
        self.covered = QRectF(self.seen)
        """The part of the scene the picture shows (the view when it was taken)."""
        states = scene.state_items
        arrows = scene.transition_items
        dragged: dict[WholePixelItem, tuple[str, str]] = {
            states[i]: ("state", i) for i in members}
        dragged.update((arrows[t], ("arrow", t)) for t in inside)
        # where each dragged item draws, from the items' own record (asking Qt's index
        # called back into Python for every item's bounds); the others shown in the view
        # are left out of the picture
        extents = {item: item.extent() for item in dragged}
        hidden_while_drawn = [(i, i.opacity()) for i in scene.items() if i not in dragged
                              and i.parentItem() is None and i.opacity() > 0.0
                              and i.isVisible() and _extent(i).intersects(self.seen)]
        for item, _ in hidden_while_drawn:
            item.setOpacity(0.0)
        box = QRectF()
        for rect in extents.values():
            if rect.intersects(self.seen):
                box = box.united(rect)
        area = view.mapFromScene(box).boundingRect().adjusted(-2, -2, 2, 2) \
            .intersected(viewport.rect()) if not box.isEmpty() else QRect()
        try:
            pixmap = self._draw(area) if not area.isEmpty() else None
        finally:
            for item, opacity in hidden_while_drawn:
                item.setOpacity(opacity)
        self.live_states: set[str] = set()
        self.live_arrows: set[str] = set()
        # the dragged items are unseen while the picture moves; those not wholly in it (cut
        # by the view's edge, or outside the view) wait until a step would show a part of
        # them that the picture does not have
        self.hidden: dict[QGraphicsItem, float] = {}
        self.pending: list[tuple[float, str, str, QRectF]] = []
        """(gap, kind, id, box) of the dragged items the picture may lack, nearest first."""
        seen = self.seen
        for item, (kind, element) in dragged.items():
            opacity = item.opacity()
            if opacity > 0.0:
                self.hidden[item] = opacity
                item.setOpacity(0.0)
            rect = extents[item]
            if not seen.contains(rect):
                self.pending.append((_gap(rect, seen), kind, element, rect))
        self.pending.sort(key=lambda entry: entry[0])
        self._next = 0
        self._near: list[tuple[float, str, str, QRectF]] = []
        self._uncached = 0
        self.picture: QGraphicsPixmapItem | None = None
        self.anchor = QPointF()
        if pixmap is not None:
            self.picture = QGraphicsPixmapItem(pixmap)
            self.picture.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
            self.picture.setZValue(PICTURE_Z)
            self.anchor = view.mapToScene(area.topLeft())
            self.picture.setPos(self.anchor)
            scene.addItem(self.picture)

    def _draw(self, area: QRect) -> QPixmap:
        """``area`` of the viewport drawn into a transparent pixmap: the items alone, from
        their cached pictures (no background)."""
        view = self.view
        viewport = view.viewport()
        ratio = viewport.devicePixelRatioF()
        pixmap = QPixmap(area.size() * ratio)
        pixmap.setDevicePixelRatio(ratio)
        pixmap.fill(Qt.GlobalColor.transparent)
        scene = self.scene
        scene.picture_pass = True
        filled = viewport.autoFillBackground()
        viewport.setAutoFillBackground(False)
        caching = view.cacheMode()
        view.setCacheMode(QGraphicsView.CacheModeFlag.CacheNone)  # far out: drawn afresh
        try:
            viewport.render(pixmap, QPoint(), QRegion(area), QWidget.RenderFlag.DrawChildren)
        finally:
            view.setCacheMode(caching)
            viewport.setAutoFillBackground(filled)
            scene.picture_pass = False
        return pixmap

    def follow(self, dx: float, dy: float, step_x: float, step_y: float) -> None:
        """The states are shown at (dx, dy) from where they were pressed, ``step_*`` from the
        last step: the picture and the items moved as themselves go there."""
        scene = self.scene
        if self.picture is not None:
            self.picture.setPos(self.anchor.x() + dx, self.anchor.y() + dy)
        for state_id in self.live_states:
            scene.state_items[state_id].setPos(scene.state_rect(state_id).topLeft())
        for tid in self.live_arrows:
            scene.transition_items[tid].shift(step_x, step_y)
        self._bring_into_view(dx, dy)

    def _bring_into_view(self, dx: float, dy: float) -> None:
        """The dragged items of which (dx, dy) would show a part the picture lacks move as
        themselves from now on."""
        seen = self.view.mapToScene(self.view.viewport().rect()).boundingRect()
        if seen != self.seen:  # the view scrolled: the gaps no longer tell
            self._near.extend(self.pending[self._next:])
            self._next = len(self.pending)
            self.seen = seen
        reach = max(abs(dx), abs(dy))
        while self._next < len(self.pending) and self.pending[self._next][0] <= reach:
            self._near.append(self.pending[self._next])
            self._next += 1
        if not self._near:
            return
        scene = self.scene
        covered = self.covered.translated(dx, dy)
        still: list[tuple[float, str, str, QRectF]] = []
        for entry in self._near:
            _, kind, element, rect = entry
            shown = rect.translated(dx, dy).intersected(seen)
            if shown.isEmpty() or covered.contains(shown):
                still.append(entry)
                continue
            item: StateItem | TransitionItem
            if kind == "state":
                item = scene.state_items[element]
                item.setPos(scene.state_rect(element).topLeft())
                self.live_states.add(element)
            else:
                item = scene.transition_items[element]
                if item.cacheMode() == QGraphicsItem.CacheMode.NoCache:
                    if self._uncached >= LIVE_UNCACHED:
                        continue  # (dropped from the watch: its cost would grow each step)
                    self._uncached += 1
                item.shift(dx, dy)
                self.live_arrows.add(element)
            self._show(item)
        self._near = still

    def _show(self, item: QGraphicsItem) -> None:
        opacity = self.hidden.pop(item, None)
        if opacity is not None:
            item.setOpacity(opacity)

    def finish(self, dx: float, dy: float, inside: set[str]) -> None:
        """Remove the picture; every dragged item goes where the scene has it (the arrows
        ``inside`` by (dx, dy)) and is seen again, moved without Qt's item index."""
        scene = self.scene
        if self.picture is not None:
            scene.removeItem(self.picture)
            self.picture = None
        scene.setItemIndexMethod(QGraphicsScene.ItemIndexMethod.NoIndex)
        for state_id in self.members:
            scene.state_items[state_id].setPos(scene.state_rect(state_id).topLeft())
        for tid in inside - self.live_arrows:
            scene.transition_items[tid].shift(dx, dy)
        for item, opacity in self.hidden.items():
            item.setOpacity(opacity)
        self.hidden = {}


class StillPicture:
    """What the view shows behind a drag of a few states, as one picture: the canvas and
    every item that stays where it is, drawn as the view's background while those items
    draw nothing (they keep their cached pictures, and take hit tests: the drop target is
    found as before). Each step then repaints the dragged states and their arrows over one
    blit, not the hundreds of boxes and arrows of a big design that their moving boxes
    cross."""

    def __init__(self, scene: DiagramScene, moving: set[QGraphicsItem],
                 far: bool = False) -> None:
        """``far``: the scene draws the design itself (zoomed far out), as the view's
        cached background: the cache is off during the drag (each step draws the picture
        and the dragged items over it)."""
        self.scene = scene
        self.moving = moving
        view = scene.views()[0]
        self.view = view
        viewport = view.viewport()
        self.seen = view.mapToScene(viewport.rect()).boundingRect()
        self.far = far
        self.caching = view.cacheMode()
        self.zoom = view.transform().m11()
        left_out = [i for i in moving if not i.flags() & NO_CONTENTS]
        for item in left_out:
            item.setFlag(NO_CONTENTS, True)
        scene.far_skip = moving
        ratio = viewport.devicePixelRatioF()
        self.pixmap = QPixmap(viewport.size() * ratio)
        self.pixmap.setDevicePixelRatio(ratio)
        view.setCacheMode(QGraphicsView.CacheModeFlag.CacheNone)
        try:
            viewport.render(self.pixmap, QPoint(), QRegion(viewport.rect()),
                            QWidget.RenderFlag.DrawChildren)
        finally:
            scene.far_skip = frozenset()
            for item in left_out:
                item.setFlag(NO_CONTENTS, False)
            if not far:
                view.setCacheMode(self.caching)
        self.hidden: set[QGraphicsItem] = set() if far else {
            i for i in scene.items(self.seen, BOUNDS)
            if i not in moving and not i.flags() & NO_CONTENTS}
        for item in self.hidden:
            item.setFlag(NO_CONTENTS, True)

    @property
    def current(self) -> bool:
        """Whether the view still shows what the picture was taken of (it did not scroll
        or zoom)."""
        view = self.view
        return view.mapToScene(view.viewport().rect()).boundingRect() == self.seen

    def draw(self, painter: QPainter) -> bool:
        """Draw the picture if ``painter`` paints its view (and the view did not move);
        False: the canvas is to be drawn as usual."""
        if painter.device() is not self.view.viewport() or not self.current:
            return False
        painter.save()
        painter.resetTransform()
        painter.drawPixmap(0, 0, self.pixmap)
        painter.restore()
        return True

    def release(self, item: QGraphicsItem) -> None:
        """``item`` changes how it looks during the drag (a drop mark): drawn as itself,
        with what is drawn over it (a container's children, the arrows among them)."""
        if item not in self.hidden:
            return
        # Qt's stacking order, topmost first: the items before it are drawn over it
        over = self.scene.items(item.sceneBoundingRect(), BOUNDS)
        for above in over[:over.index(item) + 1] if item in over else [item]:
            if above in self.hidden:
                self.hidden.discard(above)
                above.setFlag(NO_CONTENTS, False)

    def finish(self) -> None:
        """Every item draws itself again (far out: the scene draws them, cached again)."""
        for item in self.hidden:
            item.setFlag(NO_CONTENTS, False)
        self.hidden = set()
        if self.far:
            if self.view.transform().m11() == self.zoom:  # (a zoom chose the view's own)
                self.view.setCacheMode(self.caching)
            self.scene.invalidate(self.scene.sceneRect(),
                                  QGraphicsScene.SceneLayer.BackgroundLayer)
