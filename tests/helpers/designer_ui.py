"""Acting on the canvas as a user: presses, drags and double-clicks at scene positions,
sent with QTest to the view's viewport (so the view, the scene and the items all take part)."""

from __future__ import annotations

from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QDragEnterEvent, QDragMoveEvent, QDropEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

LEFT = Qt.MouseButton.LeftButton
NONE = Qt.KeyboardModifier.NoModifier


def vp(window, x: float, y: float) -> QPoint:
    """The viewport pixel showing scene point (x, y)."""
    return window.view.mapFromScene(QPointF(x, y))


def click(window, x, y, modifiers=NONE) -> None:
    QTest.mouseClick(window.view.viewport(), LEFT, modifiers, vp(window, x, y))


def double_click(window, x, y) -> None:
    QTest.mouseDClick(window.view.viewport(), LEFT, NONE, vp(window, x, y))


def drag(window, start: tuple[float, float], end: tuple[float, float], steps: int = 6,
         modifiers=NONE) -> None:
    """Press at ``start``, move in ``steps`` to ``end``, release (all scene coordinates)."""
    viewport = window.view.viewport()
    a, b = vp(window, *start), vp(window, *end)
    QTest.mousePress(viewport, LEFT, modifiers, a)
    for i in range(1, steps + 1):
        p = a + (b - a) * (i / steps)
        QTest.mouseMove(viewport, p)
    QTest.mouseRelease(viewport, LEFT, modifiers, b)


def state_centre(window, state_id: str) -> tuple[float, float]:
    c = window.scene.state_rect(state_id).center()
    return c.x(), c.y()


def state_edge(window, state_id: str) -> tuple[float, float]:
    """A point on the state's border band (where a drag draws a transition)."""
    r = window.scene.state_rect(state_id)
    return r.center().x(), r.bottom() - 3


def send_drop(window, x: float, y: float, mime) -> None:
    """A real drag-and-drop sequence of events on the canvas's viewport."""
    viewport = window.view.viewport()
    pos = QPointF(vp(window, x, y))
    copy_action = Qt.DropAction.CopyAction
    enter = QDragEnterEvent(pos, copy_action, mime, LEFT, NONE)
    QApplication.sendEvent(viewport, enter)
    assert enter.isAccepted()
    move = QDragMoveEvent(pos, copy_action, mime, LEFT, NONE)
    QApplication.sendEvent(viewport, move)
    assert move.isAccepted()
    drop = QDropEvent(pos, copy_action, mime, LEFT, NONE)
    QApplication.sendEvent(viewport, drop)
    assert drop.isAccepted()


def right_click(window, x: float, y: float):
    """A real right-click on the canvas at scene point (x, y); returns the menu it opened."""
    from PySide6.QtGui import QContextMenuEvent
    from PySide6.QtWidgets import QMenu

    viewport = window.view.viewport()
    at = vp(window, x, y)
    QTest.mouseClick(viewport, Qt.MouseButton.RightButton, NONE, at)
    event = QContextMenuEvent(QContextMenuEvent.Reason.Mouse, at, viewport.mapToGlobal(at))
    QApplication.sendEvent(viewport, event)
    menu = QApplication.activePopupWidget()
    assert isinstance(menu, QMenu)
    return menu


def menu_entry(menu, text: str):
    """The enabled action ``text`` (without its ``&``) of ``menu`` or of one of its
    submenus."""
    for action in menu.actions():
        if action.text().replace("&", "") == text:
            assert action.isEnabled(), text
            return action
        if action.menu() is not None:
            found = next((a for a in action.menu().actions()
                          if a.text().replace("&", "") == text), None)
            if found is not None:
                return found
    raise AssertionError(f"no {text!r} in the menu")


def choose(menu, text: str) -> None:
    """Pick entry ``text`` of a menu ``right_click`` opened (closing the menu first)."""
    action = menu_entry(menu, text)
    menu.close()
    action.trigger()


def ends_and_around(scene, ends: set[str]) -> set[str]:
    """The states an arrow between ``ends`` may run through: its ends, everything inside
    them and every container around them."""
    around: set[str] = set()
    for end in ends:
        around |= {s.id for s in scene.state_model(end).walk()}
        parent = scene.parent_id(end)
        while parent is not None:
            around.add(parent)
            parent = scene.parent_id(parent)
    return around
