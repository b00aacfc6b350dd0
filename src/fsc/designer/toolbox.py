"""The toolbox (the paper's Fig. 1, left): State, dragged onto the canvas, and Transition, a
tool that draws transitions by clicking a source and then a target (or dragging between them).
"""

from __future__ import annotations

from PySide6.QtCore import QMimeData, QPoint, Qt
from PySide6.QtGui import QColor, QDrag, QIcon, QPainter, QPen, QPixmap
from PySide6.QtWidgets import (
    QApplication,
    QButtonGroup,
    QLabel,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from fsc.designer.scene import TOOL_MIME, DiagramScene


def tool_mime_data(tool: str) -> QMimeData:
    """What a toolbox drag carries: the tool's name under :data:`TOOL_MIME`."""
    data = QMimeData()
    data.setData(TOOL_MIME, tool.encode())
    data.setText(tool)
    return data


def _icon(kind: str) -> QIcon:
    pixmap = QPixmap(32, 32)
    pixmap.fill(Qt.GlobalColor.transparent)
    p = QPainter(pixmap)
    p.setRenderHint(QPainter.RenderHint.Antialiasing)
    p.setPen(QPen(QColor("#2f5f8f"), 2))
    if kind == "state":
        p.setBrush(QColor("#eaf2fb"))
        p.drawRoundedRect(3, 8, 26, 16, 5, 5)
    elif kind == "transition":
        p.drawLine(4, 26, 26, 6)
        p.setBrush(QColor("#2f5f8f"))
        p.drawPolygon([QPoint(28, 4), QPoint(19, 8), QPoint(24, 13)])
    else:  # pointer
        p.setBrush(QColor("#1b1f23"))
        p.drawPolygon([QPoint(9, 4), QPoint(9, 26), QPoint(15, 20), QPoint(20, 28),
                       QPoint(23, 26), QPoint(18, 18), QPoint(25, 18)])
    p.end()
    return QIcon(pixmap)


class StateToolButton(QToolButton):
    """A button that starts a real drag-and-drop of a new state when dragged."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._press: QPoint | None = None

    def mousePressEvent(self, event) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            self._press = event.position().toPoint()
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event) -> None:
        if (self._press is not None and event.buttons() & Qt.MouseButton.LeftButton
                and (event.position().toPoint() - self._press).manhattanLength()
                >= QApplication.startDragDistance()):
            self._press = None
            self.setDown(False)
            self.start_drag()
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event) -> None:
        self._press = None
        super().mouseReleaseEvent(event)

    def start_drag(self) -> Qt.DropAction:
        drag = QDrag(self)
        drag.setMimeData(tool_mime_data("state"))
        drag.setPixmap(self.icon().pixmap(32, 32))
        drag.setHotSpot(QPoint(16, 16))
        return drag.exec(Qt.DropAction.CopyAction)


class Toolbox(QWidget):
    """Pointer, State (drag it onto the canvas) and Transition (a drawing tool)."""

    def __init__(self, scene: DiagramScene | None = None, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.scene: DiagramScene | None = None
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 6, 6, 6)
        self.pointer_button = self._button(QToolButton(), "Pointer", "pointer",
                                           "Select, move and resize (Esc)")
        self.state_button = self._button(StateToolButton(), "State", "state",
                                         "Drag onto the canvas to add a state (drop it on a "
                                         "state to nest it there); click to add one in view")
        self.transition_button = self._button(
            QToolButton(), "Transition", "transition",
            "Click a source state, then its target; or drag from one to the other.\n"
            "The pointer comes back after one; hold Shift to draw several")
        self.pointer_button.setCheckable(True)
        self.transition_button.setCheckable(True)
        self.pointer_button.setChecked(True)
        self.modes = QButtonGroup(self)
        self.modes.setExclusive(True)
        self.modes.addButton(self.pointer_button)
        self.modes.addButton(self.transition_button)
        for button in (self.pointer_button, self.state_button, self.transition_button):
            layout.addWidget(button)
        hint = QLabel("Tip: drag from a state's edge\nto another state to connect them.")
        hint.setStyleSheet("color: #6a737d; font-size: 8pt;")
        layout.addWidget(hint)
        layout.addStretch(1)
        self.pointer_button.clicked.connect(lambda: self._request(DiagramScene.SELECT))
        self.transition_button.clicked.connect(lambda: self._request(DiagramScene.TRANSITION))
        if scene is not None:
            self.set_scene(scene)

    def _button(self, button: QToolButton, text: str, icon: str, tip: str) -> QToolButton:
        button.setText(text)
        button.setIcon(_icon(icon))
        button.setToolTip(tip)
        button.setObjectName(f"tool_{icon}")
        button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        button.setAutoRaise(True)
        button.setMinimumWidth(120)
        return button

    def set_document(self, document) -> None:
        """Nothing to do: the tools work on the scene, which follows the document itself."""

    def set_scene(self, scene: DiagramScene) -> None:
        if self.scene is not None:
            self.scene.modeChanged.disconnect(self._mode_changed)
        self.scene = scene
        scene.modeChanged.connect(self._mode_changed)
        self._mode_changed(scene.mode)

    def _request(self, mode: str) -> None:
        if self.scene is not None:
            self.scene.set_mode(mode)

    def _mode_changed(self, mode: str) -> None:
        button = (self.transition_button if mode == DiagramScene.TRANSITION
                  else self.pointer_button)
        button.setChecked(True)
