"""Notes on the canvas: a text box the user writes for the people reading the design.

A note is view data (:class:`fsc.model.Note`, written in FSC's namespace): it is no part of
the behaviour. :class:`NoteLayer` keeps one :class:`NoteItem` per note of the document's
machine and turns the gestures on them into Document edits, each one undo step: drag to move,
drag the corner to resize, double-click (or Edit Note) to edit the text inline (Ctrl+Enter or
a click elsewhere keeps it, Escape gives up).
"""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import (
    QColor,
    QFocusEvent,
    QFont,
    QKeyEvent,
    QPainter,
    QPainterPath,
    QPen,
    QTextCursor,
)
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsScene,
    QGraphicsSceneMouseEvent,
    QGraphicsTextItem,
    QStyleOptionGraphicsItem,
    QWidget,
)

from fsc.designer.items import SELECTED, snap
from fsc.errors import ModelError
from fsc.model import NOTE_MIN

if TYPE_CHECKING:
    from fsc.designer.scene import DiagramScene

NOTE_FILL = QColor("#fff8c4")
NOTE_EDGE = QColor("#c9b458")
NOTE_TEXT = QColor("#3b3520")
NOTE_Z = 60000.0
"""Over the states and arrows (a note is put where it is meant to be read), under a selected
arrow."""
NOTE_FONT = QFont()
NOTE_FONT.setPointSizeF(9.0)
CORNER = 12.0
"""The folded corner, which is also the resize handle."""
PADDING = 6.0

_drag_keys = itertools.count()


class NoteItem(QGraphicsItem):
    """A note's yellow box with its text (wrapped, cut at the bottom)."""

    Type = QGraphicsItem.UserType + 3  # type: ignore[attr-defined]

    def __init__(self, note_id: str) -> None:
        super().__init__()
        self.element_id = note_id
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable)
        self.setZValue(NOTE_Z)
        self._size = (200.0, 80.0)
        self._text = ""

    def type(self) -> int:
        return self.Type

    def sync(self, note) -> None:
        self.prepareGeometryChange()
        self._size = (note.w, note.h)
        self._text = note.text
        self.setPos(note.x - note.w / 2, note.y - note.h / 2)
        self.setToolTip(note.text)
        self.update()

    def box(self) -> QRectF:
        return QRectF(0, 0, *self._size)

    def on_handle(self, local: QPointF) -> bool:
        w, h = self._size
        return QRectF(w - CORNER - 3, h - CORNER - 3, CORNER + 6, CORNER + 6).contains(local)

    def boundingRect(self) -> QRectF:
        return self.box().adjusted(-2, -2, 2, 2)

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        w, h = self._size
        selected = self.isSelected()
        painter.setPen(QPen(SELECTED if selected else NOTE_EDGE, 2.0 if selected else 1.0))
        painter.setBrush(NOTE_FILL)
        painter.drawPolygon([QPointF(0, 0), QPointF(w, 0), QPointF(w, h - CORNER),
                             QPointF(w - CORNER, h), QPointF(0, h)])
        painter.drawLine(QPointF(w - CORNER, h), QPointF(w - CORNER, h - CORNER))
        painter.drawLine(QPointF(w - CORNER, h - CORNER), QPointF(w, h - CORNER))
        painter.setPen(NOTE_TEXT)
        painter.setFont(NOTE_FONT)
        painter.drawText(self.box().adjusted(PADDING, PADDING - 2, -PADDING, -PADDING),
                         Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop
                         | Qt.TextFlag.TextWordWrap, self._text or "(empty note)")


class NoteEditor(QGraphicsTextItem):
    """The inline editor of a note's text: several lines; Ctrl+Enter or focus out keeps."""

    def __init__(self, layer: NoteLayer, note_id: str, rect: QRectF, text: str) -> None:
        super().__init__()
        self.setPlainText(text)
        self._layer = layer
        self.element_id = note_id
        self._done = False
        self.setFont(NOTE_FONT)
        self.setDefaultTextColor(NOTE_TEXT)
        self.setTextInteractionFlags(Qt.TextInteractionFlag.TextEditorInteraction)
        self.setZValue(1e9)
        self.setTextWidth(max(rect.width(), 120.0))
        self.setPos(rect.topLeft())
        self._least = QRectF(0, 0, rect.width(), rect.height())
        """At least the note's box: a press anywhere on the note is the editor's."""

    def boundingRect(self) -> QRectF:
        return super().boundingRect().united(self._least)

    def shape(self) -> QPainterPath:
        path = QPainterPath()
        path.addRect(self.boundingRect())
        return path

    def paint(self, painter: QPainter, option, widget=None) -> None:
        painter.fillRect(self.boundingRect(), QColor("white"))
        painter.setPen(QPen(SELECTED, 1.5))
        painter.drawRect(self.boundingRect().adjusted(0.5, 0.5, -0.5, -0.5))
        super().paint(painter, option, widget)

    def keyPressEvent(self, event: QKeyEvent) -> None:
        enter = event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter)
        if enter and event.modifiers() & Qt.KeyboardModifier.ControlModifier:
            self._layer.finish_edit(commit=True)
        elif event.key() == Qt.Key.Key_Escape:
            self._layer.finish_edit(commit=False)
        else:
            super().keyPressEvent(event)  # Enter alone: a new line

    def focusOutEvent(self, event: QFocusEvent) -> None:
        super().focusOutEvent(event)
        if not self._done:
            self._layer.finish_edit(commit=True)


class NoteLayer:
    """The notes of the scene's document: items, gestures and the inline editor."""

    def __init__(self, scene: DiagramScene) -> None:
        self.scene = scene
        self.items: dict[str, NoteItem] = {}
        self.editor: NoteEditor | None = None
        self._gesture: dict | None = None

    # ---- the model -----------------------------------------------------------------------

    def sync(self) -> None:
        """Bring the note items in line with the machine's notes (a design has few)."""
        notes = {n.id: n for n in self.scene._doc.machine.notes}
        for note_id in [i for i in self.items if i not in notes]:
            self.scene.removeItem(self.items.pop(note_id))
        for note_id, note in notes.items():
            item = self.items.get(note_id)
            if item is None:
                item = self.items[note_id] = NoteItem(note_id)
                self.scene.addItem(item)
            item.sync(note)

    def item_at(self, pos: QPointF) -> NoteItem | None:
        return next((i for i in self.scene.items(pos) if isinstance(i, NoteItem)), None)

    # ---- gestures: the scene hands a press to the layer first ----------------------------

    def _in_editor(self, event: QGraphicsSceneMouseEvent) -> bool:
        """A press in the open editor is the editor's (the text cursor, a selection); one
        elsewhere keeps the text typed so far and closes it."""
        editor = self.editor
        if editor is None:
            return False
        if editor.sceneBoundingRect().contains(event.scenePos()):
            return True
        self.finish_edit(commit=True)
        return False

    def press(self, event: QGraphicsSceneMouseEvent) -> bool:
        """Take a left press on a note (True: the scene does nothing more with it)."""
        if self._in_editor(event):
            QGraphicsScene.mousePressEvent(self.scene, event)
            return True
        item = self.item_at(event.scenePos())
        if item is None or not self._is_topmost(item, event.scenePos()):
            return False
        doc = self.scene._doc
        note = doc.machine.note(item.element_id)
        if event.modifiers() & Qt.KeyboardModifier.ControlModifier:
            selected = doc.selected_ids()
            doc.select([i for i in selected if i != note.id] if note.id in selected
                       else [*selected, note.id])
        else:
            doc.select([note.id])
        local = item.mapFromScene(event.scenePos())
        self._gesture = {"id": note.id, "start": event.scenePos(),
                         "box": (note.x, note.y, note.w, note.h),
                         "resize": item.on_handle(local), "key": ("note", next(_drag_keys))}
        event.accept()
        return True

    def _is_topmost(self, item: NoteItem, pos: QPointF) -> bool:
        top = next((i for i in self.scene.items(pos)
                    if i.flags() & QGraphicsItem.GraphicsItemFlag.ItemIsSelectable), None)
        return top is item

    def move(self, event: QGraphicsSceneMouseEvent) -> bool:
        g = self._gesture
        if g is None:
            return False
        x, y, w, h = g["box"]
        dx = event.scenePos().x() - g["start"].x()
        dy = event.scenePos().y() - g["start"].y()
        if g["resize"]:
            # the top-left corner stays; the size snaps to the grid
            nw = max(NOTE_MIN[0], snap(w + dx))
            nh = max(NOTE_MIN[1], snap(h + dy))
            box = (x - w / 2 + nw / 2, y - h / 2 + nh / 2, nw, nh)
            text = "Resize note"
        else:
            box = (snap(x + dx), snap(y + dy), w, h)
            text = "Move note"
        self.scene._doc.set_note_box(g["id"], box, text, merge_key=g["key"])
        event.accept()
        return True

    def release(self, event: QGraphicsSceneMouseEvent) -> bool:
        if self._gesture is None:
            return False
        self._gesture = None
        event.accept()
        return True

    def double_click(self, event: QGraphicsSceneMouseEvent) -> bool:
        if self._in_editor(event):
            QGraphicsScene.mouseDoubleClickEvent(self.scene, event)  # selects a word
            return True
        item = self.item_at(event.scenePos())
        if item is None or not self._is_topmost(item, event.scenePos()):
            return False
        self.start_edit(item.element_id)
        event.accept()
        return True

    # ---- editing the text ----------------------------------------------------------------

    def add_at(self, pos: QPointF) -> str:
        """A new note at ``pos`` (snapped), selected, its editor open."""
        note_id = self.scene._doc.add_note(snap(pos.x()), snap(pos.y()))
        self.start_edit(note_id)
        return note_id

    def start_edit(self, note_id: str) -> NoteEditor:
        self.finish_edit(commit=True)
        doc = self.scene._doc
        note = doc.machine.note(note_id)
        doc.select([note_id])
        rect = self.items[note_id].sceneBoundingRect().adjusted(2, 2, -2, -2)
        editor = self.editor = NoteEditor(self, note_id, rect, note.text)
        self.scene.addItem(editor)
        cursor = editor.textCursor()
        cursor.select(QTextCursor.SelectionType.Document)
        editor.setTextCursor(cursor)
        editor.setFocus(Qt.FocusReason.MouseFocusReason)
        self.scene.setFocusItem(editor)
        return editor

    def finish_edit(self, commit: bool) -> None:
        editor = self.editor
        if editor is None:
            return
        self.editor = None
        editor._done = True
        text = editor.toPlainText().rstrip()
        self.scene.removeItem(editor)
        if commit:
            try:
                self.scene._doc.set_note_text(editor.element_id, text)
            except ModelError as exc:
                self.scene.message.emit(f"Note not changed: {exc}")

