"""Panel test helpers: the striker design and user gestures on item views."""

from __future__ import annotations

from PySide6.QtCore import QModelIndex, QPoint, Qt
from PySide6.QtTest import QTest

from fsc.model import Action, Machine, State, Transition


def striker(platform: str | None = None) -> Machine:
    """Three states of the paper's striker, plus a second transition out of GoTo."""
    return Machine(
        name="Striker", initial="Search", platform=platform,
        states=[
            State("Search", 100, 100, actions=[Action("SearchObject")],
                  transitions=[Transition("BallKnownT", "GoTo", "robot.ballknown")]),
            State("GoTo", 300, 100, actions=[Action("GoToPose")],
                  transitions=[Transition("CloseT", "Kick", "robot.ball.distance < 0.3"),
                               Transition("LostT", "Search", "!robot.ballknown")]),
            State("Kick", 300, 300, actions=[Action("Kick")],
                  transitions=[Transition("DoneT", "Search", "")]),
        ])


def click_index(qtbot, view, index, modifier=Qt.KeyboardModifier.NoModifier) -> None:
    """A real left click on the row ``index`` of an item view."""
    view.scrollTo(index)
    rect = view.visualRect(index)
    assert rect.isValid(), f"row {index.data()!r} is not shown"
    QTest.mouseClick(view.viewport(), Qt.MouseButton.LeftButton, modifier,
                     QPoint(rect.left() + 8, rect.center().y()))


def find_row(model, text: str, column: int = 0):
    """The first index (depth first) whose display text is ``text``."""
    def visit(parent):
        for row in range(model.rowCount(parent)):
            index = model.index(row, column, parent)
            if index.data() == text:
                return index
            found = visit(model.index(row, 0, parent))
            if found is not None:
                return found
        return None
    return visit(QModelIndex())
