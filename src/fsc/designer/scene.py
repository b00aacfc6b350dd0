"""The diagram: a QGraphicsScene that draws the document's machine and turns gestures into edits.

The scene keeps an index of the model (id -> state, parent, depth, box) and an id -> item dict.
On :attr:`Document.modelChanged` it updates incrementally: a move re-lays only the states moved
(and the containers around them) and the transitions touching them; any structural change is
reconciled against the model (items added, removed or re-synced; nothing rebuilt needlessly).

Gestures: drag a state to move it (snapped to the grid, pushed as commands sharing one merge key,
so one drag is one undo step; dropped inside a composite state it is nested there); drag from a
state's edge (or with Shift, or with the Transition tool) to another state to draw a transition,
or with the Transition tool click the source and then the target (the pointer comes back after
one transition; hold Shift on the last click to keep the tool); double-click a state or a
transition's label to rename it inline; drag a composite's corner to resize it; drop the
toolbox's State on the canvas (inside a state: nested).
"""

from __future__ import annotations

import itertools
import math
import time
from collections import defaultdict
from collections.abc import Callable, Iterable, Mapping
from collections.abc import Set as AbstractSet

from PySide6.QtCore import QLineF, QPoint, QPointF, QRect, QRectF, Qt, QTimer, Signal
from PySide6.QtGui import (
    QColor,
    QFocusEvent,
    QKeyEvent,
    QPainter,
    QPainterPath,
    QPen,
    QPixmapCache,
    QTextCursor,
)
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsLineItem,
    QGraphicsScene,
    QGraphicsSceneContextMenuEvent,
    QGraphicsSceneDragDropEvent,
    QGraphicsSceneMouseEvent,
    QGraphicsTextItem,
)

from fsc.designer.document import Document
from fsc.designer.drag_picture import DragPicture, StillPicture
from fsc.designer.items import (
    COMPOSITE_MARGIN,
    COMPOSITE_MIN,
    GRID,
    OVERLAP_CODES,
    TITLE_FONT,
    TITLE_H,
    StateItem,
    TransitionItem,
    action_text,
    collapsed_size,
    snap,
    state_size,
)
from fsc.designer.notes import NoteItem, NoteLayer
from fsc.errors import FscError, ModelError
from fsc.model import State, Transition

NO_CONTENTS = QGraphicsItem.GraphicsItemFlag.ItemHasNoContents
TOOL_MIME = "application/x-fsc-tool"
"""Mime type of a toolbox drag; the payload names the tool (``b"state"``)."""

Progress = Callable[[int, int], bool]
"""``progress(done, total)`` while a design is drawn; False cancels."""
EMPTY_HINT = ("An empty design: drag a State from the toolbox here (or click State),\n"
              "then drag from a state's edge to another state to add a transition")
MANY_MOVING = 100
"""A drag of more states than this moves them without Qt's item index."""
STILL_ABOVE = 100
"""A drag of a few states over a view that shows more states than this draws what stays
still as one picture (see :class:`StillPicture`)."""
LABEL_COND_CHARS = 32
"""A condition longer than this is cut on its arrow's label."""
MARKS_DELAY_MS = 250
"""The pause after an edit before the problems are marked on the canvas."""
PROGRESS_EVERY = 250
"""Items made between two progress reports."""
CACHE_SHARE = 0.75
"""The part of Qt's pixmap cache the items' cached pictures may fill together, the smallest
first (states before arrows: their text costs most to draw); the others are drawn directly.
Pictures beyond the cache push each other out, so every paint drew every item again (4 s a
paint on 3,000 states, whose arrows' pictures, mostly transparent, needed 230 MB)."""


class BuildCancelled(FscError):
    """Drawing a design was cancelled through its progress callback."""


_drag_keys = itertools.count(1)
DEFAULT_RECT = QRectF(-2000, -2000, 6000, 5000)
"""The canvas at least; it grows (never shrinks while editing) to hold every state."""
MARGIN = 1000.0


class RectGrid:
    """Rectangles by key in the cells of a coarse grid: which ones may meet a rectangle, at a
    cost that does not grow with the design (Qt's own item index is not queried while items
    are being changed and removed: that crashed)."""

    CELL = 128.0

    def __init__(self) -> None:
        self._cells: dict[tuple[int, int], set[str]] = defaultdict(set)
        self._rects: dict[str, QRectF] = {}
        self._spans: dict[str, tuple[int, int, int, int]] = {}
        """key -> the first and last cell column and row its rectangle covers."""

    def _bounds(self, rect: QRectF) -> tuple[int, int, int, int]:
        c = self.CELL
        return (int(rect.left() // c), int(rect.top() // c), int(rect.right() // c),
                int(rect.bottom() // c))

    @staticmethod
    def _cells_of(bounds: tuple[int, int, int, int]):
        left, top, right, bottom = bounds
        for gx in range(left, right + 1):
            for gy in range(top, bottom + 1):
                yield gx, gy

    def _span(self, rect: QRectF):
        return self._cells_of(self._bounds(rect))

    def put(self, key: str, rect: QRectF) -> None:
        # (the loops written out: a re-layout of a big design puts thousands of rectangles)
        self._rects[key] = QRectF(rect)
        c = self.CELL
        bounds = (int(rect.left() // c), int(rect.top() // c), int(rect.right() // c),
                  int(rect.bottom() // c))
        old = self._spans.get(key)
        if old == bounds:
            return  # still in the same cells (most moves): only the rectangle changed
        cells = self._cells
        if old is not None:
            left, top, right, bottom = old
            for gx in range(left, right + 1):
                for gy in range(top, bottom + 1):
                    cells[gx, gy].discard(key)
        self._spans[key] = bounds
        left, top, right, bottom = bounds
        for gx in range(left, right + 1):
            for gy in range(top, bottom + 1):
                cells[gx, gy].add(key)

    def discard(self, key: str) -> None:
        self._rects.pop(key, None)
        old = self._spans.pop(key, None)
        if old is not None:
            for cell in self._cells_of(old):
                self._cells[cell].discard(key)

    def clear(self) -> None:
        self._cells.clear()
        self._rects.clear()
        self._spans.clear()

    def any_above(self, rect: QRectF, level: dict[str, float], z: float) -> bool:
        """Whether a rectangle whose ``level`` is above ``z`` meets ``rect`` (the label
        cover test: one pass over the few cells a label spans, no set built)."""
        left, top, right, bottom = rect.left(), rect.top(), rect.right(), rect.bottom()
        rects = self._rects
        for cell in self._span(rect):
            for key in self._cells.get(cell, ()):
                if level[key] > z:
                    r = rects[key]
                    if r.left() < right and left < r.right() and r.top() < bottom \
                            and top < r.bottom():
                        return True
        return False

    def along(self, a: tuple[float, float], b: tuple[float, float]) -> set[str]:
        """The keys in the cells a segment passes through: the candidates for what it
        crosses, far fewer than in its bounding box when it runs diagonally (a grid walk,
        one cell at a time, as in ray casting)."""
        c = self.CELL
        x, y = int(a[0] // c), int(a[1] // c)
        end_x, end_y = int(b[0] // c), int(b[1] // c)
        dx, dy = b[0] - a[0], b[1] - a[1]
        step_x, step_y = (1 if dx > 0 else -1), (1 if dy > 0 else -1)
        # the segment's parameter at the next vertical and horizontal cell border
        next_x = ((x + (step_x > 0)) * c - a[0]) / dx if dx else math.inf
        next_y = ((y + (step_y > 0)) * c - a[1]) / dy if dy else math.inf
        delta_x = c / abs(dx) if dx else math.inf
        delta_y = c / abs(dy) if dy else math.inf
        cells = self._cells
        found: set[str] = set(cells.get((x, y), ()))
        for _ in range(abs(end_x - x) + abs(end_y - y)):
            if next_x < next_y:
                x, next_x = x + step_x, next_x + delta_x
            else:
                y, next_y = y + step_y, next_y + delta_y
            found.update(cells.get((x, y), ()))
        return found

    def meeting(self, rect: QRectF) -> set[str]:
        found: set[str] = set()
        for cell in self._span(rect):
            found |= self._cells.get(cell, set())
        return {k for k in found if self._rects[k].intersects(rect)}


class RenameEditor(QGraphicsTextItem):
    """The inline editor over a state's title or a transition's label."""

    def __init__(self, scene: DiagramScene, element_id: str, rect: QRectF) -> None:
        super().__init__(element_id)
        self._scene = scene
        self.element_id = element_id
        self._done = False
        self.setFont(TITLE_FONT)
        self.setDefaultTextColor(QColor("#1b1f23"))
        self.setTextInteractionFlags(Qt.TextInteractionFlag.TextEditorInteraction)
        self.setZValue(1e9)
        width = max(rect.width(), self.boundingRect().width() + 20)
        self.setTextWidth(width)
        self.setPos(rect.center().x() - width / 2,
                    rect.center().y() - self.boundingRect().height() / 2)

    def paint(self, painter: QPainter, option, widget=None) -> None:
        painter.fillRect(self.boundingRect(), QColor("white"))
        painter.setPen(QPen(QColor("#e06c00"), 1.5))
        painter.drawRect(self.boundingRect().adjusted(0.5, 0.5, -0.5, -0.5))
        super().paint(painter, option, widget)

    def text(self) -> str:
        return self.toPlainText().strip()

    def keyPressEvent(self, event: QKeyEvent) -> None:
        if event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            # a refused id stays in the editor to be corrected (Escape gives up)
            self._scene.finish_rename(commit=True, keep_refused=True)
        elif event.key() == Qt.Key.Key_Escape:
            self._scene.finish_rename(commit=False)
        else:
            super().keyPressEvent(event)

    def focusOutEvent(self, event: QFocusEvent) -> None:
        super().focusOutEvent(event)
        if not self._done:
            self._scene.finish_rename(commit=True)


class DiagramScene(QGraphicsScene):
    """Draws a :class:`Document`'s machine; every gesture becomes a Document edit."""

    message = Signal(str)
    """A short message for the status bar (a refused edit says why)."""
    transitionActivated = Signal(str)
    """The user double-clicked a transition's arrow (open its condition in the Code Editor)."""
    stateActivated = Signal(str)
    includeActivated = Signal(str)
    """A state that reuses a design (``src=``) was double-clicked: open that design."""
    """The user asked to edit a state's actions (double-click on its action list)."""
    modeChanged = Signal(str)
    contextMenuRequested = Signal(str, QPointF, QPoint)
    """A right-click: (the state or transition under it, "" for the canvas; the scene
    position; the screen position for the menu)."""

    SELECT, TRANSITION = "select", "transition"
    LABEL_RECHECK_LIMIT = 200
    """A move of more states than this does not re-place the labels of unrelated arrows."""
    LABELS_LATER_ABOVE = 200
    """A redraw of more arrows than this (opening a big design, undoing its layout) shows
    every label at its home spot first; the search for free places follows in slices once
    the window has painted (about half of an arrow's drawing time)."""
    LABEL_SLICE_S = 0.03
    """How long one slice of that search may keep the event loop."""
    LABELS_DELAY_MS = 50
    """How long after such a redraw the search starts (the window paints first)."""

    def __init__(self, document: Document, parent=None) -> None:
        super().__init__(parent)
        self.document: Document | None = None
        self.state_items: dict[str, StateItem] = {}
        self.transition_items: dict[str, TransitionItem] = {}
        self._states: dict[str, State] = {}
        self._parent: dict[str, str | None] = {}
        self._shown_as: dict[str, str] = {}
        """State id -> the collapsed composite it is drawn as (hidden states only)."""
        self._depth: dict[str, int] = {}
        self._z_of: dict[str, float] = {}
        self._rects: dict[str, QRectF] = {}
        self._trans: dict[str, tuple[State, Transition, int, int, int]] = {}
        self._adjacent: dict[str, set[str]] = defaultdict(set)
        self._exporting = False
        self._far_out = False
        self._cache_zoom = 1.0
        self._caches_chosen = 0
        """How often the items' cached pictures were chosen (:meth:`_apply_cache`)."""
        self.picture_pass = False
        """Set while a drag's picture is drawn: no background, transparent around the items."""
        self._still: StillPicture | None = None
        """While a few states are dragged over a big design: what stays still, as a picture."""
        self.far_skip: AbstractSet[QGraphicsItem] = frozenset()
        """Far out, the items the scene leaves out of its drawing (while the picture of what
        stays still during a drag is drawn)."""
        self._lifted: set[str] = set()
        self._label_mode = "id"
        # the problems are marked on the canvas once typing or a drag pauses (the checker
        # runs on the whole design; the Problems panel reads the same cached result)
        self._marks_timer = QTimer(self)
        self._marks_timer.setSingleShot(True)
        self._marks_timer.setInterval(MARKS_DELAY_MS)
        self._marks_timer.timeout.connect(self._marks_due)
        self._state_grid = RectGrid()
        self._label_grid = RectGrid()
        self._label_spots = RectGrid()
        self._labels_later = False
        """Set while a big batch of arrows is drawn: their labels are placed afterwards."""
        self._unplaced: dict[str, bool] = {}
        """The arrows whose labels wait at their home spot (True) or were shifted with
        their arrow (False: only their spot is to be taken), in the order they were drawn."""
        # a press on a big selection takes the picture of the drag once the event loop is
        # free (see _prepare_drag)
        self._prepare_timer = QTimer(self)
        self._prepare_timer.setSingleShot(True)
        self._prepare_timer.setInterval(0)
        self._prepare_timer.timeout.connect(self._prepare_pressed)
        self._labels_timer = QTimer(self)
        self._labels_timer.setSingleShot(True)
        self._labels_timer.timeout.connect(self._place_some_labels)
        self._routes: dict[str, tuple[QRectF, QRectF, list[QPointF]]] = {}
        """Transition id -> (its source box, its target box, waypoints) of an arrow routed
        around the states (View > Route Arrows, auto layout); used while both boxes stay
        where they were when it was routed."""
        self._syncing_selection = False
        self._mode = self.SELECT
        self._gesture: dict | None = None
        self._pending_source: str | None = None
        self._rubber_line: QGraphicsLineItem | None = None
        self._editor: RenameEditor | None = None
        self.notes = NoteLayer(self)
        self.setSceneRect(DEFAULT_RECT)
        self.selectionChanged.connect(self._scene_selection_changed)
        self.selectionChanged.connect(self._redraw_far)
        self.set_document(document)

    @property
    def exporting(self) -> bool:
        """While the diagram is rendered for Export Image: plain white behind it, and the
        items paint themselves (an SVG gets text and lines, not the pixmaps of the cache)."""
        return self._exporting

    @exporting.setter
    def exporting(self, value: bool) -> None:
        if value:
            self.place_labels()  # (an image or a print shows every label where it belongs)
        self._exporting = value
        self._apply_cache()

    def set_far_out(self, far: bool, zoom: float | None = None) -> None:
        """Zoomed far out, items are a few pixels: drawing them is cheaper than caching
        thousands of tiny pictures (the first paint of a huge design seen whole). ``zoom``:
        the view's, which decides what the cached pictures would cost (:data:`CACHE_SHARE`)."""
        changed = far != self._far_out or (zoom is not None and zoom != self._cache_zoom)
        self._far_out = far
        if zoom is not None and zoom != self._cache_zoom:
            self._cache_zoom = zoom
            for item in itertools.chain[StateItem | TransitionItem](
                    self.state_items.values(), self.transition_items.values()):
                item.set_pixel_zoom(zoom)
        if changed:
            self._apply_cache()

    def _apply_cache(self) -> None:
        self._caches_chosen += 1
        cached = QGraphicsItem.CacheMode.DeviceCoordinateCache
        direct = QGraphicsItem.CacheMode.NoCache
        items = list(itertools.chain[QGraphicsItem](self.state_items.values(),
                                                    self.transition_items.values()))
        if self._exporting or self._far_out:
            chosen: set[QGraphicsItem] = set()
        else:
            scale = self._cache_zoom ** 2 * 4 / 1024  # scene units squared -> KB of picture
            sizes: list[tuple[bool, float, int]] = []
            for item in items:
                box = item.boundingRect()
                sizes.append((isinstance(item, TransitionItem), box.width() * box.height()
                              * scale, len(sizes)))
            sizes.sort()
            room = QPixmapCache.cacheLimit() * CACHE_SHARE
            chosen = set()
            for _, kb, index in sizes:
                if kb > room:
                    break
                room -= kb
                chosen.add(items[index])
        for item in items:
            mode = cached if item in chosen else direct
            if item.cacheMode() != mode:
                item.setCacheMode(mode)
        # far out, the scene draws the items itself (drawBackground): Qt leaves them alone
        drawn_here = self._drawn_here
        for item in items:
            if bool(item.flags() & NO_CONTENTS) != drawn_here:
                item.setFlag(NO_CONTENTS, drawn_here)
        self.invalidate(self.sceneRect(), QGraphicsScene.SceneLayer.BackgroundLayer)

    @property
    def pixel_zoom(self) -> float:
        """The view's zoom, at which the items' bounds are whole pixels."""
        return self._cache_zoom

    @property
    def _drawn_here(self) -> bool:
        """Whether the scene draws the boxes and arrows itself (far out, not exporting)."""
        return self._far_out and not self._exporting

    def _redraw_far(self, *_) -> None:
        """Far out, the items do not repaint themselves (:meth:`_draw_simply` draws them in
        the background, which the view keeps as a picture): draw it again after a change."""
        if self._drawn_here:
            self.invalidate(self.sceneRect(), QGraphicsScene.SceneLayer.BackgroundLayer)

    # ---- the document --------------------------------------------------------------------

    def set_document(self, document: Document, progress: Progress | None = None,
                     fit: Callable[[], object] | None = None) -> None:
        """Draw ``document``; ``progress(done, total)`` is told while the items are made
        and may cancel (:class:`BuildCancelled`: call set_document again with another
        document, the scene is half drawn). ``fit``: called once the items are made, before
        their cached pictures are chosen (a view fitting itself to the new design: the
        pictures are chosen once, at the zoom it shows them at)."""
        if self.document is not None:
            self.document.changed.disconnect(self._marks_timer.start)
            self.document.changed.disconnect(self._redraw_far)
            self.document.diagnosticsChanged.disconnect(self._marks_timer.start)
            self.document.modelChanged.disconnect(self._model_changed)
            self.document.selectionChanged.disconnect(self._document_selection_changed)
            self.document.includesChanged.disconnect(self._includes_changed)
        self.document = document
        self._marks_timer.stop()  # (not due while a big design is drawn and events go through)
        document.changed.connect(self._marks_timer.start)
        document.changed.connect(self._redraw_far)
        document.diagnosticsChanged.connect(self._marks_timer.start)
        document.modelChanged.connect(self._model_changed)
        document.selectionChanged.connect(self._document_selection_changed)
        document.includesChanged.connect(self._includes_changed)
        self.reconcile(progress)
        chosen = self._caches_chosen
        if fit is not None:
            fit()
        if self._caches_chosen == chosen:  # (the fit kept the zoom)
            self._apply_cache()  # the new items' pictures, as the zoom asks
        self._document_selection_changed()
        self._marks_timer.start()

    @property
    def _doc(self) -> Document:
        """The document: set by __init__, so None only while __init__ runs."""
        assert self.document is not None
        return self.document

    # ---- the model index -----------------------------------------------------------------

    def state_model(self, state_id: str) -> State:
        return self._states[state_id]

    def has_state(self, state_id: str) -> bool:
        return state_id in self._states

    def include_preview(self, state_id: str):
        """What a state that reuses a design shows of that design's file (None: it does
        not reuse one)."""
        return self._doc.include_preview(state_id)

    def _includes_changed(self) -> None:
        """A reused design was saved: its including states draw its new contents."""
        for state_id, item in self.state_items.items():
            if self._states[state_id].is_include:
                item.sync(self)

    def state_rect(self, state_id: str) -> QRectF:
        return QRectF(self._rects[state_id])

    def depth(self, state_id: str) -> int:
        return self._depth[state_id]

    def shown_id(self, state_id: str) -> str:
        """The state drawn for ``state_id``: itself, or the collapsed composite hiding it
        (arrows to and from hidden states end on that box)."""
        return self._shown_as.get(state_id, state_id)

    def is_hidden(self, state_id: str) -> bool:
        return state_id in self._shown_as

    def _arrow_hidden(self, source: State, transition: Transition) -> bool:
        """An arrow inside a collapsed composite (both ends hidden in the same box, or a
        stub of a hidden state) is not drawn."""
        if source.id not in self._shown_as:
            return False
        target = transition.target
        return target is None or target not in self._states or \
            self.shown_id(target) == self._shown_as[source.id]

    def parent_id(self, state_id: str) -> str | None:
        return self._parent[state_id]

    def _top_of(self, state_id: str) -> str:
        """The top-level state holding ``state_id`` (itself at the top level)."""
        top = state_id
        while (up := self._parent[top]) is not None:
            top = up
        return top

    def is_initial(self, state_id: str) -> bool:
        parent = self._parent[state_id]
        siblings = (self._doc.machine.states if parent is None
                    else self._states[parent].children)
        initial = (self._doc.machine.initial if parent is None
                   else self._states[parent].initial)
        if initial is None:
            return bool(siblings) and siblings[0].id == state_id
        return initial == state_id

    def label_hidden(self, rect: QRectF, z: float) -> bool:
        """Whether a state drawn over an arrow at z value ``z`` covers ``rect`` (its label)."""
        return self._state_grid.any_above(rect, self._z_of, z)

    def label_crowded(self, rect: QRectF, transition_id: str) -> bool:
        """Whether another arrow's label or a container's title is where ``rect`` is."""
        if any(other != transition_id for other in self._label_spots.meeting(rect)):
            return True
        for state_id in self._state_grid.meeting(rect):
            if self._states[state_id].is_composite:
                box = self._rects[state_id]
                if QRectF(box.left(), box.top(), box.width(), TITLE_H).intersects(rect):
                    return True
        return False

    def label_later(self, transition_id: str) -> bool:
        """Whether the arrow being drawn leaves its label at its home spot for now (a big
        batch); the label is then placed by :meth:`place_labels` in the drawing order."""
        self._unplaced.pop(transition_id, None)
        if not self._labels_later:
            return False
        self._unplaced[transition_id] = True
        return True

    def _draw_arrows_in_batch(self, count: int) -> None:
        self._labels_later = count > self.LABELS_LATER_ABOVE

    def _end_batch(self) -> None:
        self._labels_later = False
        if self._unplaced:
            self._labels_timer.start(self.LABELS_DELAY_MS)

    def place_labels(self, limit_s: float | None = None) -> bool:
        """Place the labels left at their home spot (all, or those ``limit_s`` seconds
        allow); True when none is left."""
        deadline = None if limit_s is None else time.perf_counter() + limit_s
        placed = False
        while self._unplaced:
            tid = next(iter(self._unplaced))
            search = self._unplaced.pop(tid)
            arrow = self.transition_items.get(tid)
            if arrow is not None and search:
                arrow.place_label(self)
                placed = True
            elif arrow is not None:
                self._label_spots.put(tid, arrow.label_rect())
            if deadline is not None and time.perf_counter() >= deadline:
                break
        if placed:
            self._redraw_far()  # (an arrow with no readable place is drawn over the states)
        return not self._unplaced

    def _place_some_labels(self) -> None:
        if not self.place_labels(self.LABEL_SLICE_S):
            self._labels_timer.start(0)

    def set_label_spot(self, transition_id: str, rect: QRectF) -> None:
        """Where a transition's label is drawn (other labels keep out of it)."""
        self._label_spots.put(transition_id, rect)

    def set_label_home(self, transition_id: str, rect: QRectF) -> None:
        """Where a transition's label sits when nothing covers it (kept to find the labels a
        moved state may uncover or cover)."""
        self._label_grid.put(transition_id, rect)

    def transition_info(self, transition_id: str) -> tuple[State, Transition, int, int, int]:
        """(source state, transition, priority 1.., lane, number of lanes) of a transition."""
        return self._trans[transition_id]

    def _index_states(self) -> None:
        self._states.clear()
        self._parent.clear()
        self._shown_as.clear()
        self._depth.clear()
        self._z_of.clear()

        def visit(states: list[State], parent: str | None, depth: int,
                  hidden_by: str | None) -> None:
            for s in states:
                self._states[s.id] = s
                self._parent[s.id] = parent
                self._depth[s.id] = depth
                self._z_of[s.id] = depth * 10.0  # the z value its item is drawn at
                if hidden_by is not None:
                    self._shown_as[s.id] = hidden_by
                closed = hidden_by or (s.id if s.collapsed and s.children else None)
                visit(s.children, s.id, depth + 1, closed)

        visit(self._doc.machine.states, None, 0, None)

    def _index_transitions(self) -> None:
        self._trans.clear()
        self._adjacent = defaultdict(set)
        groups: dict[tuple, list[tuple[State, Transition, int]]] = defaultdict(list)
        shown = self._shown_as
        for s in self._states.values():
            here = shown.get(s.id, s.id)  # arrows of hidden states leave the collapsed box
            for i, t in enumerate(s.transitions):
                if t.target is None or t.target not in self._states:
                    # targetless, or a target that does not exist (the checker reports it):
                    # drawn as a stub, so it can still be selected and fixed
                    key: tuple = ("stub", here)
                elif (there := shown.get(t.target, t.target)) == here:
                    key = ("loop", here)
                else:
                    key = ("pair", *sorted((here, there)))
                groups[key].append((s, t, i))
                self._adjacent[s.id].add(t.id)
                if t.target in self._states:
                    self._adjacent[t.target].add(t.id)
        for members in groups.values():
            for lane, (s, t, i) in enumerate(members):
                self._trans[t.id] = (s, t, i + 1, lane, len(members))

    def _room_for_children(self, state_id: str, left: float, top: float
                           ) -> tuple[float, float]:
        """The least width and height of a composite whose top-left corner is (left, top)
        that still holds its children with a margin below its title bar."""
        children = [self._rects[c.id] for c in self._states[state_id].children]
        w = max([COMPOSITE_MIN[0] / 2] + [r.right() + COMPOSITE_MARGIN - left
                                          for r in children])
        h = max([COMPOSITE_MIN[1] / 2] + [r.bottom() + COMPOSITE_MARGIN - top
                                          for r in children])
        return snap(w + GRID / 2), snap(h + GRID / 2)

    def _layout(self, state: State) -> QRectF:
        """Compute (and store) the box of a state and, first, of its children."""
        if not state.children:
            w, h = state_size(state)
            rect = self._rects[state.id] = QRectF(state.x - w / 2, state.y - h / 2, w, h)
            return rect
        child_rects = [self._layout(c) for c in state.children]
        if state.w is not None and state.h is not None:
            rect = QRectF(state.x - state.w / 2, state.y - state.h / 2, state.w, state.h)
            # children a file puts on the title bar: the title is drawn above them (the
            # container grows upwards by as much), not hidden under them; the children stay
            # where the file has them, so what is drawn is what a drag or the file says
            title = QRectF(rect.left(), rect.top(), rect.width(), TITLE_H)
            on_title = [r.top() for r in child_rects if r.intersects(title)]
            if on_title:
                rect.setTop(min(on_title) - TITLE_H - GRID)
        else:
            # drawn to fit: around its children with a margin and room for the title,
            # growing only on the side a child went (not evenly around its centre, which
            # crowded the neighbours)
            left = min(r.left() for r in child_rects) - COMPOSITE_MARGIN
            right = max(r.right() for r in child_rects) + COMPOSITE_MARGIN
            top = min(r.top() for r in child_rects) - TITLE_H - COMPOSITE_MARGIN
            bottom = max(r.bottom() for r in child_rects) + COMPOSITE_MARGIN
            w = max(COMPOSITE_MIN[0], right - left)
            h = max(COMPOSITE_MIN[1], bottom - top)
            rect = QRectF((left + right - w) / 2, (top + bottom - h) / 2, w, h)
        if state.collapsed:
            # a closed box where the open container's centre is; the children keep their
            # places (hidden) for when it is opened again
            w, h = collapsed_size(state)
            centre = rect.center()
            rect = QRectF(centre.x() - w / 2, centre.y() - h / 2, w, h)
        self._rects[state.id] = rect
        return rect

    # ---- reacting to the document --------------------------------------------------------

    def reconcile(self, progress: Progress | None = None) -> None:
        """Bring the items in line with the model: add, remove, re-sync."""
        # removing a selected item makes Qt report a selection change; that is not the user's
        # choice and must not reach the document (which already knows the new selection)
        self._syncing_selection = True
        try:
            self._reconcile(progress)
        finally:
            self._syncing_selection = False
        self._document_selection_changed()
        self._fit_scene_rect(reset=True)

    def _reconcile(self, progress: Progress | None = None) -> None:
        self.cancel_gesture()
        # the labels left to place wait for the end of the drawing (its progress steps let
        # events through: they would place labels of a half-drawn design)
        self._labels_timer.stop()
        self._index_states()
        self._rects.clear()
        for s in self._doc.machine.states:
            self._layout(s)
        self._state_grid.clear()
        for state_id, rect in self._rects.items():
            if state_id not in self._shown_as:
                self._state_grid.put(state_id, rect)
        self._index_transitions()
        for state_id in [i for i in self.state_items if i not in self._states]:
            self.removeItem(self.state_items.pop(state_id))
        for tid in [i for i in self.transition_items if i not in self._trans]:
            self.removeItem(self.transition_items.pop(tid))
            self._label_grid.discard(tid)
            self._label_spots.discard(tid)
            self._unplaced.pop(tid, None)
        # re-sync only the items whose drawing inputs changed: a structural edit of a big
        # design then costs a walk over the model, not a redraw of every item
        signatures: dict[str, tuple] = {}
        total = len(self._states) + len(self._trans)

        def tell(done: int) -> None:
            if progress is not None and done % PROGRESS_EVERY == 0 and not progress(done,
                                                                                    total):
                raise BuildCancelled("drawing the design was cancelled")

        for done, state_id in enumerate(self._states):
            tell(done)
            hidden = state_id in self._shown_as
            signatures[state_id] = sig = self._state_signature(state_id)
            item = self.state_items.get(state_id)
            if item is None:
                item = self.state_items[state_id] = StateItem(state_id)
                if self._far_out:
                    item.setCacheMode(QGraphicsItem.CacheMode.NoCache)
                self.addItem(item)
            elif item.signature == sig:
                continue
            item.sync(self)
            item.setVisible(not hidden)
            item.signature = sig
        self._draw_arrows_in_batch(len(self._trans))
        try:
            self._sync_arrows(signatures, tell)
        finally:
            self._end_batch()
        self.notes.sync()

    def _state_signature(self, state_id: str) -> tuple:
        """What a state's item is drawn from (an item drawn from the same is not redrawn)."""
        state = self._states[state_id]
        return (self._rects[state_id].getRect(), state.is_composite, self.is_initial(state_id),
                tuple(action_text(a) for a in state.actions), self._depth[state_id],
                state.color, state.collapsed, state_id in self._shown_as)

    def _arrow_signature(self, tid: str, signatures: Mapping[str, tuple]) -> tuple:
        """What a transition's arrow is drawn from, given its ends' ``signatures``."""
        source, t, priority, lane, lanes = self._trans[tid]
        target_sig = signatures.get(t.target) if t.target is not None else None
        return (signatures[source.id], target_sig, t.target, t.cond, priority, lane, lanes,
                self.shown_id(source.id),
                None if t.target is None or target_sig is None else self.shown_id(t.target))

    def _sync_arrows(self, signatures: dict[str, tuple], tell: Callable[[int], None]) -> None:
        for done, (tid, (source, t, _, _, _)) in enumerate(self._trans.items(),
                                                           len(self._states)):
            tell(done)
            arrow_sig = self._arrow_signature(tid, signatures)
            arrow = self.transition_items.get(tid)
            if arrow is None:
                arrow = self.transition_items[tid] = TransitionItem(tid)
                if self._far_out:
                    arrow.setCacheMode(QGraphicsItem.CacheMode.NoCache)
                self.addItem(arrow)
            elif arrow.signature == arrow_sig:
                continue
            arrow.sync(self)
            arrow.setVisible(not self._arrow_hidden(source, t))
            arrow.signature = arrow_sig

    def _fit_scene_rect(self, ids=None, reset: bool = False) -> None:
        """Make room on the canvas for every state (or the given ones), with a margin."""
        rects = self._rects.values() if ids is None else (self._rects[i] for i in ids)
        wanted = QRectF(DEFAULT_RECT) if reset else self.sceneRect()
        grown = QRectF(wanted)
        for rect in rects:
            if not grown.contains(rect):
                grown = grown.united(rect.adjusted(-MARGIN, -MARGIN, MARGIN, MARGIN))
        if grown != self.sceneRect():
            self.setSceneRect(grown)

    def _model_changed(self, change) -> None:
        self._drop_still()  # (an edit during a drag: nothing may be drawn from before it)
        if change.structure or change.view & self._states.keys():
            self.reconcile()  # (a colour or a collapse: only the items concerned are redrawn)
            return
        if change.view:
            self.notes.sync()
        state_ids = {i for i in change.geometry | change.content if i in self._states}
        transition_ids = {i for i in change.content if i in self._trans}
        if transition_ids:
            self._index_transitions()  # priorities and labels
        if state_ids:
            self._relayout(state_ids, redraw={i for i in change.content if i in self._states})
        for tid in transition_ids:
            self.transition_items[tid].sync(self)

    def _relayout(self, state_ids: set[str], redraw: AbstractSet[str] = frozenset()) -> None:
        """Re-lay the given states, their subtrees and the containers around them; the
        ``redraw`` ones changed what they show (actions, initial marker...)."""
        touched: set[str] = set()
        tops: set[str] = set()
        for state_id in state_ids:
            top = self._top_of(state_id)
            tops.add(top)
        for top in tops:
            touched.update(s.id for s in self._states[top].walk())
        before = {i: QRectF(self._rects[i]) for i in touched}
        for top in tops:
            self._layout(self._states[top])
        # a state that only moved (same size) gets its new place, not a redraw; an arrow
        # whose ends all moved by one step is shifted as it is: a drag of a whole selection
        # then costs a move per item, not a new path per arrow
        shift: dict[str, tuple[float, float] | None] = {}
        for state_id in touched:
            old, new = before[state_id], self._rects[state_id]
            if state_id in self._shown_as:
                self._state_grid.discard(state_id)
            else:
                self._state_grid.put(state_id, new)
            item = self.state_items[state_id]
            if old.size() == new.size() and state_id not in redraw:
                shift[state_id] = (new.left() - old.left(), new.top() - old.top())
                item.setPos(new.topLeft())
            else:
                shift[state_id] = None
                item.sync(self)
        self._fit_scene_rect(touched)
        edges: set[str] = set()
        for state_id in touched:
            edges |= self._adjacent.get(state_id, set())
        nearby: set[str] = set()
        if len(touched) <= self.LABEL_RECHECK_LIMIT:
            # labels whose place a moved state covered, or covers now, are placed again (a
            # move of very many states leaves the other arrows' labels where they are)
            for rect in itertools.chain(before.values(), (self._rects[i] for i in touched)):
                nearby |= self._label_grid.meeting(rect)
        self._draw_arrows_in_batch(len(nearby | edges))
        try:
            self._redraw_arrows(nearby, edges, shift)
        finally:
            self._end_batch()
        self._vouch(shift, nearby | edges)

    def _vouch(self, states: dict[str, tuple[float, float] | None],
               transition_ids: set[str]) -> None:
        """The given items are drawn as a reconcile would draw them now: their signatures
        say so, and the next structural edit (a drop into a composite after a move of every
        state, an undo of an auto layout) leaves them alone instead of drawing all again.
        ``states``: the states laid out again, by their move (None: drawn afresh)."""
        state_items, arrows = self.state_items, self.transition_items
        signatures: dict[str, tuple] = {}

        def signature(state_id: str) -> tuple:
            # a state that only moved is drawn from what it was, at its new place
            old = state_items[state_id].signature
            if old is not None and states.get(state_id) is not None:
                return (self._rects[state_id].getRect(), *old[1:])
            return self._state_signature(state_id)

        for state_id in states:
            signatures[state_id] = state_items[state_id].signature = signature(state_id)
        for tid in transition_ids:
            source, transition = self._trans[tid][:2]
            for end in (source.id, transition.target):
                if end is not None and end in self._states and end not in signatures:
                    signatures[end] = signature(end)
            old = arrows[tid].signature
            arrows[tid].signature = (
                (signatures[source.id], signatures.get(transition.target or ""), *old[2:])
                if old is not None else self._arrow_signature(tid, signatures))

    def _redraw_arrows(self, nearby: set[str], edges: set[str],
                       shift: dict[str, tuple[float, float] | None]) -> None:
        for tid in nearby - edges:
            self.transition_items[tid].sync(self)
        still = (0.0, 0.0)
        states, trans, items = self._states, self._trans, self.transition_items
        for tid in edges:
            arrow = items[tid]
            source, transition = trans[tid][:2]
            step = shift.get(source.id, still)
            target = transition.target
            if target in states and target != source.id and shift.get(target, still) != step:
                step = None
            if step == still:
                continue  # its ends are where they were drawn (a drag's preview put them)
            if step is not None:
                arrow.shift(*step)
                if tid in self._routes:
                    self._shift_route(tid, *step)
                label = arrow.label_rect()
                self._label_grid.put(tid, label)
                if self._labels_later and tid not in self._unplaced:
                    self._unplaced[tid] = False  # its spot is taken in the drawing order
                elif tid not in self._unplaced:
                    self._label_spots.put(tid, label)
            else:
                arrow.sync(self)  # an end moved alone, or was resized

    # ---- arrows routed around states ------------------------------------------------------

    ROUTE_BUDGET = 2.0
    """Processor seconds a routing pass may search for ways round (past them, arrows get
    the cheap detour only): routing a big design stays quick. The shortest arrows go
    first: they are the most and the cheapest."""

    def route_arrows(self, transition_ids=None) -> int:
        """Route the arrows (all, or the given ones) that would cross a state around the
        states in their way; returns how many were routed. Done on request and after an
        auto layout, never while dragging: a route holds while both its ends stay put."""
        from fsc.routing import Router

        ids = list(self._trans) if transition_ids is None else list(transition_ids)
        ids.sort(key=self._arrow_span)
        router = Router({i: (r.left(), r.top(), r.right(), r.bottom())
                         for i, r in self._rects.items() if i not in self._shown_as},
                        self._parent, budget=self.ROUTE_BUDGET)
        routed = 0
        for tid in ids:
            waypoints = self._route_of_arrow(tid, router)
            if waypoints:
                routed += 1
            elif tid not in self._routes:
                continue
            else:
                del self._routes[tid]
            self.transition_items[tid].sync(self)
        return routed

    def _arrow_span(self, tid: str) -> float:
        source, transition = self._trans[tid][:2]
        if transition.target not in self._states:
            return 0.0
        a = self._rects[self.shown_id(source.id)].center()
        b = self._rects[self.shown_id(transition.target or "")].center()
        return abs(a.x() - b.x()) + abs(a.y() - b.y())

    def _route_of_arrow(self, tid: str, router) -> list[QPointF] | None:
        source, transition, _priority, lane, lanes = self._trans[tid]
        target = transition.target
        if target is None or target not in self._states or self._arrow_hidden(source,
                                                                              transition):
            return None
        here, there = self.shown_id(source.id), self.shown_id(target)
        a, b = self._rects[here], self._rects[there]
        if here == there or a.contains(b) or b.contains(a):
            return None  # loops and arrows to a container are drawn their own way
        # the boxes the arrow may run through: its ends, what is inside them (the part of
        # the line in an end box is not drawn) and the containers around them
        exempt = {s.id for end in (here, there) for s in self._states[end].walk()}
        for end in (here, there):
            parent = self._parent[end]
            while parent is not None:
                exempt.add(parent)
                parent = self._parent[parent]
        ca, cb = a.center(), b.center()
        # parallel arrows between one pair keep their distance along the whole way
        offset = (lane - (lanes - 1) / 2) * 20.0
        length = QLineF(ca, cb).length() or 1.0
        nx, ny = -(cb.y() - ca.y()) / length * offset, (cb.x() - ca.x()) / length * offset
        points = router.route((ca.x() + nx, ca.y() + ny), (cb.x() + nx, cb.y() + ny), exempt)
        if not points:
            return None
        waypoints = [QPointF(x, y) for x, y in points]
        self._routes[tid] = (QRectF(a), QRectF(b), waypoints)
        return waypoints

    def route_of(self, transition_id: str, a: QRectF, b: QRectF) -> list[QPointF] | None:
        """The waypoints of a routed arrow whose ends are still the boxes ``a`` and ``b``;
        None otherwise (a route whose end moved is dropped: the arrow is drawn as usual)."""
        found = self._routes.get(transition_id)
        if found is None:
            return None
        if found[0] != a or found[1] != b:
            del self._routes[transition_id]
            return None
        return found[2]

    def _shift_route(self, transition_id: str, dx: float, dy: float) -> None:
        found = self._routes.get(transition_id)
        if found is not None:
            a, b, waypoints = found
            self._routes[transition_id] = (a.translated(dx, dy), b.translated(dx, dy),
                                           [p + QPointF(dx, dy) for p in waypoints])

    # ---- arrow labels ----------------------------------------------------------------------

    @property
    def label_mode(self) -> str:
        """What an arrow's label shows: "id" (``T1 (2)``), "condition" or "both"."""
        return self._label_mode

    def set_label_mode(self, mode: str) -> None:
        if mode not in ("id", "condition", "both"):
            raise ValueError(f"no label mode {mode!r}")
        if mode != self._label_mode:
            self._label_mode = mode
            for arrow in self.transition_items.values():
                arrow.sync(self)

    def arrow_label(self, transition: Transition, priority: int) -> str:
        """The label of an arrow in the current mode; a long condition is cut (the tooltip
        has it whole)."""
        cond = transition.cond.strip() or "always"
        if len(cond) > LABEL_COND_CHARS:
            cond = cond[:LABEL_COND_CHARS - 1] + "\u2026"
        if self._label_mode == "condition":
            return f"[{priority}] {cond}"
        if self._label_mode == "both":
            return f"{transition.id} ({priority}): {cond}"
        return f"{transition.id} ({priority})"

    # ---- context menus --------------------------------------------------------------------

    def contextMenuEvent(self, event: QGraphicsSceneContextMenuEvent) -> None:
        pos = event.scenePos()
        top = next((i for i in self.items(pos)
                    if isinstance(i, (StateItem, TransitionItem, NoteItem))), None)
        if isinstance(top, (TransitionItem, NoteItem)):
            element = top.element_id
        else:
            item = self.state_item_at(pos)
            element = item.element_id if item is not None else ""
        if element and element not in self._doc.selected_ids():
            self._doc.select([element])  # the menu acts on what is right-clicked
        self.contextMenuRequested.emit(element, pos, event.screenPos())
        event.accept()

    # ---- problems on the canvas -----------------------------------------------------------

    def _marks_due(self) -> None:
        if self._gesture is not None:
            # the mouse is held (a drag): nothing it shows may change under it, and a mark
            # on a state redraws its picture; the marks follow the release
            self._marks_timer.start()
            return
        self.refresh_marks()

    def refresh_marks(self) -> None:
        """Mark each state and transition with the diagnostics about it (an overlap marks
        both transitions of the pair)."""
        found: dict[str, list] = defaultdict(list)
        for diagnostic in self._doc.diagnostics():
            if diagnostic.element:
                found[diagnostic.element].append(diagnostic)
            if diagnostic.code in OVERLAP_CODES:
                for other in diagnostic.related:
                    found[other].append(diagnostic)
        # a collapsed composite shows what is said about the states and arrows it hides
        for element in list(found):
            if element in self._shown_as:
                owner: str | None = self._shown_as[element]
            elif element in self._trans and self._arrow_hidden(*self._trans[element][:2]):
                owner = self.shown_id(self._trans[element][0].id)
            else:
                owner = None
            if owner is not None:
                found[owner] = found[owner] + found[element]
        items = itertools.chain[StateItem | TransitionItem](self.state_items.values(),
                                                            self.transition_items.values())
        for item in items:
            item.set_marks(tuple(found.get(item.element_id, ())))
        self._redraw_far()

    # ---- selection, both ways ------------------------------------------------------------

    def _scene_selection_changed(self) -> None:
        if self._syncing_selection or self.document is None:
            return
        self._lift_selected_arrows()
        ids = [item.element_id for item in self.selectedItems()
               if isinstance(item, (StateItem, TransitionItem, NoteItem))]
        # keep the document's order for what stays selected, then the new ones
        current = self.document.selected_ids()
        ordered = [i for i in current if i in ids] + [i for i in ids if i not in current]
        self._syncing_selection = True
        try:
            self.document.select(ordered)
        finally:
            self._syncing_selection = False

    def _document_selection_changed(self) -> None:
        if self._syncing_selection:
            return
        wanted = set(self._doc.selected_ids())
        self._syncing_selection = True
        try:
            for items in (self.state_items, self.transition_items, self.notes.items):
                for element_id, item in items.items():
                    selected = element_id in wanted
                    if item.isSelected() != selected:
                        item.setSelected(selected)
        finally:
            self._syncing_selection = False
        self._lift_selected_arrows()

    def _lift_selected_arrows(self) -> None:
        """A selected arrow is drawn over the states (the one being edited is never hidden)."""
        now = {item.element_id for item in self.selectedItems()
               if isinstance(item, TransitionItem)}
        for tid in self._lifted - now:
            if tid in self.transition_items:
                self.transition_items[tid].set_lifted(False)
        for tid in now - self._lifted:
            self.transition_items[tid].set_lifted(True)
        self._lifted = now

    def select_all(self) -> None:
        """Select every state (the transitions among them go along with a copy, a delete or
        a move; selecting them too would lift every arrow over the states)."""
        shown = [i for i in self._states if i not in self._shown_as]
        self._doc.select(shown)
        self.message.emit(f"Selected {len(shown)} states")

    def _zoom(self) -> float:
        views = self.views()
        return views[0].transform().m11() if views else 1.0

    # ---- modes ---------------------------------------------------------------------------

    @property
    def mode(self) -> str:
        return self._mode

    def set_mode(self, mode: str) -> None:
        if mode != self._mode:
            self.cancel_gesture()
            self._mode = mode
            self.modeChanged.emit(mode)

    # ---- hit testing ---------------------------------------------------------------------

    def state_item_at(self, pos: QPointF,
                      exclude: AbstractSet[str] = frozenset()) -> StateItem | None:
        """The innermost state whose box holds ``pos``."""
        best: StateItem | None = None
        for item in self.items(pos):
            if isinstance(item, StateItem) and item.element_id not in exclude:
                if item.box().contains(item.mapFromScene(pos)):
                    if best is None or self._depth[item.element_id] > self._depth[best.element_id]:
                        best = item
        return best

    def container_at(self, pos: QPointF, exclude: set[str]) -> str | None:
        """The innermost composite state holding ``pos``, other than the excluded ones."""
        best: str | None = None
        for state_id, rect in self._rects.items():
            state = self._states[state_id]
            if state_id in exclude or not state.is_composite or state.collapsed \
                    or state_id in self._shown_as:
                continue
            if rect.contains(pos) and (best is None or self._depth[state_id] > self._depth[best]):
                best = state_id
        return best

    def _top_selected_states(self) -> list[str]:
        selected = [i for i in self._doc.selected_ids() if i in self._states]
        chosen = set(selected)

        def has_selected_ancestor(state_id: str) -> bool:
            parent = self._parent[state_id]
            while parent is not None:
                if parent in chosen:
                    return True
                parent = self._parent[parent]
            return False

        return [i for i in selected if not has_selected_ancestor(i)]

    # ---- mouse gestures ------------------------------------------------------------------

    def mousePressEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        if self.document is not None and event.button() == Qt.MouseButton.LeftButton:
            self.document.interacting = True  # the guard proof waits for the release
        if self._editor is not None and not self._editor.sceneBoundingRect().contains(
                event.scenePos()):
            self.finish_rename(commit=True)
        if event.button() == Qt.MouseButton.RightButton:
            event.accept()  # the context menu follows: a right-press keeps the selection
            return
        if event.button() != Qt.MouseButton.LeftButton:
            super().mousePressEvent(event)
            return
        if self._pending_source is None and self.notes.press(event):
            return
        pos = event.scenePos()
        item = self.state_item_at(pos)
        top = self.itemAt(pos, self.views()[0].transform()) if self.views() else None
        dragging_selection = (item is not None and item.isSelected()
                              and len(self._doc.selected_ids()) > 1)
        if (isinstance(top, TransitionItem) and self._pending_source is None
                and not dragging_selection):
            # an arrow (or its label) drawn over a state: the click is for the arrow (but a
            # press on a selected state among others drags the selection, even under an arrow
            # that the selection lifted over it)
            super().mousePressEvent(event)
            return
        if self._pending_source is not None:
            # Transition tool, second click: the target
            source = self._pending_source
            self.cancel_gesture()
            if item is not None and self._add_transition(source, item.element_id):
                self._transition_tool_done(event)
            event.accept()
            return
        if item is not None:
            local = item.mapFromScene(pos)
            shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
            if self._mode == self.TRANSITION or shift or (
                    item.in_border_band(local, self._zoom()) and not item.on_handle(local)):
                self._begin_connect(item.element_id, pos)
                event.accept()
                return
            if item.on_handle(local):
                rect = self.state_rect(item.element_id)
                self._gesture = {"kind": "resize", "id": item.element_id, "start": pos,
                                 "top_left": (rect.left(), rect.top()),
                                 "size": (rect.width(), rect.height()),
                                 "key": ("resize", next(_drag_keys))}
                event.accept()
                return
        if dragging_selection and self._mode == self.SELECT and not (
                event.modifiers() & Qt.KeyboardModifier.ControlModifier):
            # Qt would give the press to whatever is drawn on top (an arrow) and select it
            # alone: the selection is kept for the drag (a click without a move selects
            # the state alone on release, as Qt does)
            event.accept()
        else:
            super().mousePressEvent(event)  # selection (Ctrl toggles) and rubber band
        if item is not None and self._mode == self.SELECT:
            ctrl = bool(event.modifiers() & Qt.KeyboardModifier.ControlModifier)
            if not item.isSelected():
                if ctrl:
                    return  # Ctrl-click adds it on release; nothing to drag yet
                # the item under a press is always part of what is dragged
                self._doc.select([item.element_id])
            moving = self._top_selected_states()
            members = {s.id for i in moving for s in self._states[i].walk()}
            self._gesture = {
                "kind": "move", "start": pos, "key": ("move", next(_drag_keys)),
                "origins": {i: (self._states[i].x, self._states[i].y) for i in moving},
                "anchor": (self._states[item.element_id].x, self._states[item.element_id].y),
                "members": members, "shown": (0.0, 0.0), "arrows": None,
                "moved": False, "drop": None, "pressed": item.element_id,
                "kept_selection": dragging_selection,
            }
            self._doc.interacting = True
            self._prepare_timer.start()

    def mouseMoveEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        if self.notes.move(event):
            return
        g = self._gesture
        pos = event.scenePos()
        if g is None:
            if self._rubber_line is not None and self._pending_source is not None:
                self._update_rubber_line(pos)
            super().mouseMoveEvent(event)
            return
        if g["kind"] == "move":
            # the state under the pointer snaps to the grid; the others keep their distance
            # to it (the selection moves as one piece)
            ax, ay = g["anchor"]
            dx = snap(ax + pos.x() - g["start"].x()) - ax
            dy = snap(ay + pos.y() - g["start"].y()) - ay
            if (dx, dy) != g["shown"]:
                g["moved"] = True
                self._preview_move(g, dx, dy)
            self._show_drop_target(g, pos)
        elif g["kind"] == "resize":
            # the corner follows the pointer, the opposite corner stays; never smaller than
            # what the children need (they would spill out and look top-level)
            left, top = g["top_left"]
            min_w, min_h = self._room_for_children(g["id"], left, top)
            w = max(min_w, snap(g["size"][0] + pos.x() - g["start"].x()))
            h = max(min_h, snap(g["size"][1] + pos.y() - g["start"].y()))
            state = self._states[g["id"]]
            box = (left + w / 2, top + h / 2, w, h)
            if box != (state.x, state.y, state.w, state.h):
                self._doc.set_boxes({g["id"]: box}, f"Resize state {g['id']}",
                                    merge_key=g["key"])
        elif g["kind"] == "connect":
            self._update_rubber_line(pos)
        event.accept()

    def mouseReleaseEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        self._doc.interacting = False
        if self.notes.release(event):
            return
        g = self._gesture
        if g is None:
            super().mouseReleaseEvent(event)
            return
        self._gesture = None
        pos = event.scenePos()
        if g["kind"] == "move":
            if g["moved"]:
                self._drop(g, pos)
            else:
                if "picture" in g or self._still is not None:
                    self._end_preview(g)  # (taken for a drag that did not come)
                if g.get("kept_selection"):
                    self._doc.select([g["pressed"]])
            super().mouseReleaseEvent(event)
        elif g["kind"] == "connect":
            target = self.state_item_at(pos)
            moved = QLineF(g["start"], pos).length() >= 4
            if not moved and self._mode == self.TRANSITION:
                # a click on the source: the next click picks the target
                self._pending_source = g["source"]
                self.message.emit(f"Transition from {g['source']}: click the target state "
                                  "(Esc cancels)")
                return
            self._remove_rubber_line()
            if target is not None and (moved or target.element_id != g["source"]):
                if self._add_transition(g["source"], target.element_id):
                    self._transition_tool_done(event)
            elif moved:
                self.message.emit("A transition must end on a state")
        event.accept()

    def mouseDoubleClickEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        if self.notes.double_click(event):
            return
        pos = event.scenePos()
        # the topmost state or arrow: an arrow that runs under a state does not take the
        # double-click meant for the state
        top = next((i for i in self.items(pos) if isinstance(i, (StateItem, TransitionItem))),
                   None)
        if isinstance(top, TransitionItem):
            if top.label_rect().contains(pos):
                self.start_rename(top.element_id)
            else:
                self.transitionActivated.emit(top.element_id)
            event.accept()
            return
        item = self.state_item_at(pos)
        if item is not None and self._states[item.element_id].is_include \
                and item.mapFromScene(pos).y() > TITLE_H:
            self.includeActivated.emit(item.element_id)  # its contents are another file's
            event.accept()
            return
        if item is not None and self._states[item.element_id].collapsed \
                and item.mapFromScene(pos).y() > TITLE_H:
            self._doc.set_collapsed(item.element_id, False)  # open it where it is
            event.accept()
            return
        if item is not None:
            local = item.mapFromScene(pos)
            if local.y() > TITLE_H and not self._states[item.element_id].is_composite:
                self.stateActivated.emit(item.element_id)
            else:
                self.start_rename(item.element_id)
            event.accept()
            return
        super().mouseDoubleClickEvent(event)

    # keyed by int: QKeyEvent.key() gives an int (Qt.Key members are ints)
    NUDGE: dict[int, tuple[int, int]] = {
        Qt.Key.Key_Left: (-1, 0), Qt.Key.Key_Right: (1, 0), Qt.Key.Key_Up: (0, -1),
        Qt.Key.Key_Down: (0, 1)}

    def keyPressEvent(self, event: QKeyEvent) -> None:
        if self._editor is not None:
            super().keyPressEvent(event)  # the inline editor has the keys
            return
        if event.key() == Qt.Key.Key_Escape and (self._gesture or self._pending_source):
            self.cancel_gesture()
            event.accept()
            return
        if event.key() == Qt.Key.Key_Escape and self._mode != self.SELECT:
            # a second Escape (or one with nothing half-drawn) puts the pointer back
            self.set_mode(self.SELECT)
            self.message.emit("Pointer tool")
            event.accept()
            return
        if event.key() in self.NUDGE and self._gesture is None:
            moving = self._top_selected_states()
            if moving:
                # arrow keys move the selection one grid step (Shift: five); a run of
                # presses on one selection is one undo step
                dx, dy = self.NUDGE[event.key()]
                step = GRID * (5 if event.modifiers() & Qt.KeyboardModifier.ShiftModifier
                               else 1)
                positions = {i: (self._states[i].x + dx * step, self._states[i].y + dy * step)
                             for i in moving}
                self._doc.move_states(positions, merge_key=("nudge", tuple(moving)))
                event.accept()
                return
        super().keyPressEvent(event)

    def cancel_gesture(self) -> None:
        if self.document is not None:
            self.document.interacting = False
        g, self._gesture = self._gesture, None
        self._pending_source = None
        self._remove_rubber_line()
        if g is not None and g["kind"] == "move" and g["moved"]:
            self._end_preview(g)
            self._relayout(set(g["origins"]))  # back to where the model has them
        elif g is not None and ("picture" in g or self._still is not None):
            self._end_preview(g)  # (taken for a drag that did not come)

    # ---- moving states: a preview while the mouse moves, one edit on release -------------

    def _preview_move(self, g: dict, dx: float, dy: float) -> None:
        """Show the dragged states at offset (dx, dy) from where they were pressed, without
        editing the model: their boxes and items move, the arrows among them move along, the
        arrows to the others are drawn again. The release makes it one edit.

        A drag of many states moves one picture of them instead (taken just after the
        press, see :meth:`_prepare_drag`): moving each item would re-index it, and every box
        whose device position moved by a fraction of a pixel is painted again; the items go
        to the new place on release."""
        step_x, step_y = dx - g["shown"][0], dy - g["shown"][1]
        g["shown"] = (dx, dy)
        members: set[str] = g["members"]
        first = g["arrows"] is None
        if first:
            self._prepare_drag(g)
        elif self._still is not None and not self._still.current:
            self._drop_still()  # the view scrolled or zoomed under the drag
        inside, across = g["arrows"]
        for state_id in members:
            self._rects[state_id].translate(step_x, step_y)
        picture: DragPicture | None = g.get("picture")
        if picture is not None:
            picture.follow(dx, dy, step_x, step_y)
        else:
            for state_id in members:
                self.state_items[state_id].setPos(self._rects[state_id].topLeft())
            for tid in inside:
                self.transition_items[tid].shift(step_x, step_y)
        for tid in across:
            self.transition_items[tid].sync(self)
        self._redraw_far()

    def _prepare_pressed(self) -> None:
        if self._gesture is not None and self._gesture["kind"] == "move":
            self._prepare_drag(self._gesture)

    def _prepare_drag(self, g: dict) -> None:
        """Sort the arrows of the states a press took into those among them and those to
        the others; for many states, take the picture that moves instead of them, for a few
        over a big design the picture of what stays still. Called when the event loop is
        free after the press (the hand has not moved them yet), or by the first step if it
        comes first; a click without a move gives it back."""
        if g["arrows"] is not None:
            return  # (the first step came first)
        members: set[str] = g["members"]
        inside: list[str] = []
        across: list[str] = []
        for state_id in members:
            for tid in self._adjacent.get(state_id, ()):
                source, transition = self._trans[tid][:2]
                ends = {source.id, transition.target} & self._states.keys()
                (inside if ends <= members else across).append(tid)
        g["arrows"] = (set(inside), set(across))
        if len(members) > MANY_MOVING and self.views():
            g["picture"] = DragPicture(self, members, set(inside))
            self._redraw_far()
        else:
            self._take_still(members, set(inside) | set(across))

    def _take_still(self, members: set[str], arrows: set[str]) -> None:
        """A drag of a few states over a view full of items: the rest is drawn as one
        picture meanwhile (each step then repaints little more than the dragged states)."""
        views = self.views()
        if self._exporting or not views or any(
                v.isVisible() for v in views[1:]):  # (a second view would lose the items)
            return
        view = views[0]
        seen = view.mapToScene(view.viewport().rect()).boundingRect()
        if len(self._state_grid.meeting(seen)) <= STILL_ABOVE:
            return  # (counting the states is enough: arrows come with them)
        moving: set[QGraphicsItem] = {self.state_items[i] for i in members}
        moving.update(self.transition_items[t] for t in arrows)
        self._still = StillPicture(self, moving, far=self._drawn_here)

    def _drop_still(self) -> None:
        """Every item is drawn as itself again (the end of the drag, or a change that the
        picture of what stays still would not show)."""
        still, self._still = self._still, None
        if still is not None:
            still.finish()

    def _end_preview(self, g: dict) -> None:
        self._drop_still()
        self._set_drop_mark(None)
        picture: DragPicture | None = g.pop("picture", None)
        if picture is not None:
            # the items go where the picture showed them (the drop's edit, or a cancel's
            # relayout, then puts them where the model says)
            dx, dy = g["shown"]
            picture.finish(dx, dy, g["arrows"][0])
        g["shown"] = (0.0, 0.0)
        if self.itemIndexMethod() != QGraphicsScene.ItemIndexMethod.BspTreeIndex:
            self.setItemIndexMethod(QGraphicsScene.ItemIndexMethod.BspTreeIndex)
        self._redraw_far()

    def _drop_target(self, g: dict, pos: QPointF) -> tuple[str | None, str | None]:
        """(container, refusal) for dragged states released at ``pos``: the innermost
        composite state under the pointer (None: the top level), or why the drop is refused
        (on a plain state, or one that would take an initial state from its container)."""
        members: set[str] = g["members"]
        under = self.state_item_at(pos, exclude=members)
        if under is not None and not self._states[under.element_id].is_composite:
            return None, (f"Cannot drop onto {under.element_id}: only a composite state "
                          "takes states inside it")
        if under is not None and self._states[under.element_id].collapsed:
            return None, (f"Cannot drop into {under.element_id} while it is collapsed: "
                          "expand it first")
        container = under.element_id if under is not None else None
        for state_id in g["origins"]:
            old = self._parent[state_id]
            if container != old and self.is_initial(state_id):
                where = f"{old}'s" if old is not None else "the machine's"
                return None, (f"{state_id} is {where} initial state: make another state "
                              "initial before moving it out")
        return container, None

    def _show_drop_target(self, g: dict, pos: QPointF) -> None:
        container, refusal = self._drop_target(g, pos)
        changed = {self._parent[i] for i in g["origins"]} != {container}
        mark = ("refused", None) if refusal else ("into", container) if changed else None
        if mark != g["drop"]:
            g["drop"] = mark
            self._set_drop_mark(container if changed and not refusal else None)
            if refusal:
                self.message.emit(refusal)
            elif changed:
                self.message.emit(f"Drop into {container}" if container
                                  else "Drop at the top level")
            else:
                self.message.emit("")

    def _set_drop_mark(self, state_id: str | None) -> None:
        for item in self.state_items.values():
            if item.drop_mark and item.element_id != state_id:
                item.drop_mark = False
                item.update()
        if state_id is not None and state_id in self.state_items:
            item = self.state_items[state_id]
            item.drop_mark = True
            if self._still is not None:
                self._still.release(item)  # (its look changes: drawn over the picture)
            item.update()
        self._redraw_far()

    def _drop(self, g: dict, pos: QPointF) -> None:
        """The release of a drag: one edit that moves the states and, when the pointer is
        over another container (highlighted during the drag), nests them there."""
        container, refusal = self._drop_target(g, pos)
        dx, dy = g["shown"]
        self._end_preview(g)
        if refusal:
            self._relayout(set(g["origins"]))
            self.message.emit(refusal + " (the states went back)")
            return
        if container is not None:
            # not on the container's title bar, where the drop would hide its name
            limit = self._rects[container].top() + TITLE_H + GRID
            low = min(self._rects[i].top() for i in g["origins"])
            if low < limit:
                dy += snap(limit - low + GRID / 2)
        positions = {i: (x + dx, y + dy) for i, (x, y) in g["origins"].items()}
        parents = {i: container for i in g["origins"] if self._parent[i] != container}
        try:
            self._doc.move_states(positions, merge_key=g["key"], parents=parents or None)
        except ModelError as exc:
            self._relayout(set(g["origins"]))
            self.message.emit(str(exc))
            return
        if parents:
            where = f"into {container}" if container else "to the top level"
            self.message.emit(f"Moved {', '.join(parents)} {where}")

    # ---- drawing a transition ------------------------------------------------------------

    def _begin_connect(self, source_id: str, pos: QPointF) -> None:
        self._gesture = {"kind": "connect", "source": source_id, "start": pos}
        self._rubber_line = QGraphicsLineItem(QLineF(self.state_rect(source_id).center(), pos))
        pen = QPen(QColor("#e06c00"), 1.5, Qt.PenStyle.DashLine)
        self._rubber_line.setPen(pen)
        self._rubber_line.setZValue(1e8)
        self.addItem(self._rubber_line)

    def _update_rubber_line(self, pos: QPointF) -> None:
        if self._rubber_line is not None:
            line = self._rubber_line.line()
            self._rubber_line.setLine(QLineF(line.p1(), pos))

    def _remove_rubber_line(self) -> None:
        if self._rubber_line is not None:
            self.removeItem(self._rubber_line)
            self._rubber_line = None

    def _add_transition(self, source: str, target: str) -> bool:
        """Add the transition (selected afterwards); False when the model refuses it."""
        try:
            tid = self._doc.add_transition(source, target)
        except ModelError as exc:
            self.message.emit(str(exc))
            return False
        self._doc.select([tid])
        self.message.emit(f"Added transition {tid}: {source} -> {target}")
        return True

    def _transition_tool_done(self, event: QGraphicsSceneMouseEvent) -> None:
        # as in Qt Creator's SCXML editor and Groot, drawing a transition is one gesture:
        # the pointer comes back after it, unless Shift keeps the tool for the next one
        if self._mode == self.TRANSITION and not (
                event.modifiers() & Qt.KeyboardModifier.ShiftModifier):
            self.set_mode(self.SELECT)

    # ---- inline rename -------------------------------------------------------------------

    def start_rename(self, element_id: str) -> RenameEditor:
        self.finish_rename(commit=True)
        if element_id in self.state_items:
            item = self.state_items[element_id]
            rect = item.mapRectToScene(item.title_rect())
        else:
            rect = self.transition_items[element_id].label_rect()
        self._doc.select([element_id])  # what is being renamed is what is selected
        editor = RenameEditor(self, element_id, rect)
        self._editor = editor
        self.addItem(editor)
        cursor = editor.textCursor()
        cursor.select(QTextCursor.SelectionType.Document)
        editor.setTextCursor(cursor)
        editor.setFocus(Qt.FocusReason.MouseFocusReason)
        self.setFocusItem(editor)
        return editor

    @property
    def rename_editor(self) -> RenameEditor | None:
        return self._editor

    def finish_rename(self, commit: bool, keep_refused: bool = False) -> None:
        """Close the inline editor, renaming when ``commit``. With ``keep_refused`` (Enter),
        an id the model refuses leaves the editor open with the typed text, so it is not lost;
        otherwise (focus moved away) the refusal is reported and the old id stays."""
        editor = self._editor
        if editor is None:
            return
        new_id = editor.text()
        if commit and new_id and new_id != editor.element_id:
            try:
                self._doc.rename(editor.element_id, new_id)
            except ModelError as exc:
                if keep_refused:
                    self.message.emit(f"Rename refused: {exc} (Esc keeps "
                                      f"{editor.element_id!r})")
                    return
                self.message.emit(f"Rename refused: {exc}")
        self._editor = None
        editor._done = True
        self.removeItem(editor)

    # ---- drops from the toolbox ----------------------------------------------------------

    def _accepts(self, event: QGraphicsSceneDragDropEvent) -> bool:
        return event.mimeData().hasFormat(TOOL_MIME)

    def dragEnterEvent(self, event: QGraphicsSceneDragDropEvent) -> None:
        if self._accepts(event):
            event.acceptProposedAction()
        else:
            event.ignore()

    def dragMoveEvent(self, event: QGraphicsSceneDragDropEvent) -> None:
        if self._accepts(event):
            event.acceptProposedAction()
        else:
            event.ignore()

    def dropEvent(self, event: QGraphicsSceneDragDropEvent) -> None:
        if not self._accepts(event):
            event.ignore()
            return
        tool = bytes(event.mimeData().data(TOOL_MIME).data()).decode()
        if tool == "state":
            pos = event.scenePos()
            self.add_state_at(pos)
            event.acceptProposedAction()
        else:
            event.ignore()

    def spot_for(self, state_id: str, parent_id: str | None) -> tuple[float, float]:
        """Where ``state_id`` goes when it moves into ``parent_id`` (None: top level) without
        a drag: below the container's lowest child, or below the top-level state it leaves
        (which may shrink to a plain state: below stays clear of it), so it is drawn inside its
        new container and not over its old one."""
        rect = self._rects[state_id]
        if parent_id is None:
            top = self._top_of(state_id)
            if top == state_id:
                return self._states[state_id].x, self._states[state_id].y
            outer = self._rects[top]
            return snap(outer.center().x()), snap(outer.bottom() + 4 * GRID + rect.height() / 2)
        container = self._rects[parent_id]
        others = [c.id for c in self._states[parent_id].children if c.id != state_id]
        if not others:
            return snap(container.center().x()), snap(container.center().y() + TITLE_H)
        bottom = max(self._rects[c].bottom() for c in others)
        return snap(container.center().x()), snap(bottom + 2 * GRID + rect.height() / 2)

    def add_state_at(self, pos: QPointF) -> str | None:
        """Add a state at ``pos`` (snapped); inside a state, as its child."""
        container = self.state_item_at(pos)
        parent_id = container.element_id if container is not None else None
        if parent_id is not None and self._states[parent_id].collapsed:
            self.message.emit(f"{parent_id} is collapsed: expand it to add a state inside")
            return None
        x, y = snap(pos.x()), snap(pos.y())
        if parent_id is not None:
            # not under the container's title bar
            top = self.state_rect(parent_id).top() + TITLE_H + 30
            y = max(y, snap(top + GRID))
        try:
            new_id = self._doc.add_state(x, y, parent_id)
        except ModelError as exc:
            self.message.emit(str(exc))
            return None
        self._doc.select([new_id])
        where = f" inside {parent_id}" if parent_id is not None else ""
        self.message.emit(f"Added state {new_id}{where} (F2 renames it)")
        # the keys now act on the new state (Delete, arrows, F2, Ctrl+C), not on whatever
        # field had the focus before the toolbox was used
        for view in self.views():
            view.setFocus(Qt.FocusReason.OtherFocusReason)
            break
        return new_id

    # ---- showing a run (the Run panel drives this) ----------------------------------------

    def show_run(self, active: list[str], taken: str | None = None,
                 checked: list[tuple[str, bool]] | None = None) -> None:
        """Highlight the active chain, the transition taken and the conditions evaluated
        (an engine step's ``active``, ``transition`` and ``checked``). View state only."""
        self._drop_still()  # (what stays still during a drag changes how it looks)
        self.clear_run()
        for state_id in active:
            item = self.state_items.get(state_id)
            if item is not None:
                item.run_mark = "active"
                item.run_leaf = state_id == active[-1]
                item.update()
        for tid, value in checked or []:
            arrow = self.transition_items.get(tid)
            if arrow is not None:
                arrow.run_mark = bool(value)
                arrow.update()
        if taken is not None and taken in self.transition_items:
            self.transition_items[taken].run_mark = "taken"
            self.transition_items[taken].update()
        self._redraw_far()

    def clear_run(self) -> None:
        self._drop_still()
        marked = itertools.chain[StateItem | TransitionItem](self.state_items.values(),
                                                             self.transition_items.values())
        for item in marked:
            if item.run_mark is not None:
                item.run_mark = None
                item.update()
        self._redraw_far()

    # ---- the picture ---------------------------------------------------------------------

    def items_rect(self) -> QRectF:
        """The bounding box of the diagram (states, transitions and notes), for fit and
        export; the same at any zoom (a fit at the zoom it chose finds the same box)."""
        rect = QRectF()
        for item in itertools.chain[StateItem | TransitionItem](self.state_items.values(),
                                                                self.transition_items.values()):
            if item.isVisible():
                rect = rect.united(item.extent())
        for note in self.notes.items.values():
            if note.isVisible():
                rect = rect.united(note.sceneBoundingRect())
        return rect

    def drawBackground(self, painter: QPainter, rect: QRectF | QRect) -> None:
        still = self._still
        if still is not None and still.draw(painter):
            # what stays still during a drag, as it was drawn when the drag began (far out
            # the dragged states and their arrows are drawn here too, over it)
            if self._drawn_here:
                self._draw_simply(painter, QRectF(rect), only=still.moving)
            return
        if not self.picture_pass:  # the picture of dragged states: transparent around them
            self._draw_canvas(painter, rect)
        if self._drawn_here:
            self._draw_simply(painter, QRectF(rect))

    def _draw_simply(self, painter: QPainter, rect: QRectF,
                     only: AbstractSet[QGraphicsItem] | None = None) -> None:
        """Far out, the scene draws the plain boxes and lines itself, a stacking level at a
        time, all boxes or lines of one colour in one call: Qt's call of each item's paint
        cost more than the drawing (a paint of 10,000 states took seconds). The items keep
        their place, their hit tests and their selection. ``only``: just these items (the
        dragged ones over the picture of what stays still); ``far_skip``: not these."""
        skip = self.far_skip
        boxes: dict[float, dict[tuple[int, int], list[QRectF]]] = defaultdict(
            lambda: defaultdict(list))
        bars: dict[float, dict[int, list[QRectF]]] = defaultdict(lambda: defaultdict(list))
        lines: dict[float, dict[int, list[QLineF]]] = defaultdict(lambda: defaultdict(list))
        paths: dict[float, list[tuple[int, QPainterPath, QPointF]]] = defaultdict(list)
        colours: dict[int, QColor] = {}
        states: Iterable[StateItem] = self.state_items.values()
        arrows: Iterable[TransitionItem] = self.transition_items.values()
        if only is not None:
            states = [i for i in only if isinstance(i, StateItem)]
            arrows = [i for i in only if isinstance(i, TransitionItem)]
        for state in states:
            if not state.isVisible() or state.opacity() == 0.0 or state in skip:
                continue
            box = state.box().translated(state.pos())
            if not box.intersects(rect):
                continue
            border, fill, bar = state.simple_style()
            colours[border.rgba()] = border
            colours[fill.rgba()] = fill
            z = state.zValue()
            boxes[z][(border.rgba(), fill.rgba())].append(box)
            if bar is not None:
                colours[bar.rgba()] = bar
                bars[z][bar.rgba()].append(QRectF(box.left(), box.top(), box.width(),
                                                  TITLE_H))
        for arrow in arrows:
            if not arrow.isVisible() or arrow.opacity() == 0.0 or arrow in skip:
                continue
            pos = arrow.pos()
            if not arrow.boundingRect().translated(pos).intersects(rect):
                continue
            colour, shape = arrow.simple_style()
            colours[colour.rgba()] = colour
            if isinstance(shape, QLineF):
                lines[arrow.zValue()][colour.rgba()].append(shape.translated(pos))
            else:
                paths[arrow.zValue()].append((colour.rgba(), shape, pos))
        painter.save()
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, False)
        for z in sorted(set(boxes) | set(bars) | set(lines) | set(paths)):
            for (edge_key, fill_key), rects in boxes.get(z, {}).items():
                painter.setPen(QPen(colours[edge_key], 0))
                painter.setBrush(colours[fill_key])
                painter.drawRects(rects)
            painter.setPen(Qt.PenStyle.NoPen)
            for fill_key, rects in bars.get(z, {}).items():
                painter.setBrush(colours[fill_key])
                painter.drawRects(rects)
            painter.setBrush(Qt.BrushStyle.NoBrush)
            for line_key, segments in lines.get(z, {}).items():
                painter.setPen(QPen(colours[line_key], 0))
                painter.drawLines(segments)
            for line_key, path, at in paths.get(z, []):
                painter.setPen(QPen(colours[line_key], 0))
                painter.drawPath(path.translated(at))
        painter.restore()

    def _draw_canvas(self, painter: QPainter, rect: QRectF | QRect) -> None:
        if self.exporting:
            painter.fillRect(rect, QColor("white"))  # a picture for a report: no grid
            return
        painter.fillRect(rect, QColor("#fcfcfd"))
        step = GRID * 5
        if step * painter.worldTransform().m11() < 6:
            return  # grid lines closer than a few pixels: a grey veil, and slow to draw
        left = int(rect.left() // step) * step
        top = int(rect.top() // step) * step
        painter.setPen(QPen(QColor("#eceef1"), 0))
        lines = []
        x = left
        while x < rect.right():
            lines.append(QLineF(x, rect.top(), x, rect.bottom()))
            x += step
        y = top
        while y < rect.bottom():
            lines.append(QLineF(rect.left(), y, rect.right(), y))
            y += step
        painter.drawLines(lines)
        if not self._states:
            hint = QRectF(-320, -60, 640, 120)
            painter.fillRect(hint, QColor("#fcfcfd"))
            painter.setPen(QColor("#6a737d"))
            painter.setFont(TITLE_FONT)
            painter.drawText(hint, Qt.AlignmentFlag.AlignCenter, EMPTY_HINT)

    # ---- a run's state (drawn by fsc.designer.run_overlay) ---------------------------------

    def run_overlay(self):
        """The overlay that shows a run on this diagram (created on first use)."""
        if getattr(self, "_run_overlay", None) is None:
            from fsc.designer.run_overlay import RunOverlay

            self._run_overlay = RunOverlay(self)
        return self._run_overlay

    def show_run_state(self, active_ids, taken_id=None, checked=None, *,
                       flash: bool = False, evaluated_in=None) -> None:
        """:meth:`show_run` (the items' own marks) plus the overlay: the taken transition
        flashes (``flash``) and each transition of the states that stepped (``evaluated_in``,
        default ``active_ids``) says whether its condition was evaluated and with what value
        (``checked`` of an explain-mode StepRecord)."""
        self.show_run(list(active_ids), taken_id, list(checked or []))
        self.run_overlay().show(active_ids, taken_id, checked, flash=flash,
                                evaluated_in=evaluated_in)

    def clear_run_state(self) -> None:
        self.clear_run()
        self.run_overlay().clear()

    def set_breakpoints(self, element_ids) -> None:
        """Mark the states and transitions that have a breakpoint."""
        self.run_overlay().set_breakpoints(element_ids)
