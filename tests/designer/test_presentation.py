"""Colours per state and composites collapsed to a box, driven through the canvas's context
menu, the shortcut, double-click and the property browser; each change one undo step, saved
in the file, and drawn (on the canvas and in an exported picture)."""

from __future__ import annotations

from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QColor
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QColorDialog, QDialogButtonBox

from fsc.designer.items import TITLE_H
from helpers.designer_ui import choose, double_click, drag, right_click, state_centre

CTRL_SHIFT = Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier


def boxed(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Box")
    doc.add_state(-80, 40, parent_id="Box", state_id="In1")
    doc.add_state(80, 40, parent_id="Box", state_id="In2")
    doc.resize_state("Box", 400, 300)
    doc.add_state(500, 0, state_id="Free")
    doc.add_transition("Free", "In2", "robot.b0", transition_id="Enter")
    doc.add_transition("In1", "In2", "robot.b1", transition_id="Inside")
    doc.add_transition("In2", "Free", "robot.b2", transition_id="Leave")
    doc.undo_stack.clear()
    return doc


def on_border(rect, point: QPointF, slack: float = 1.5) -> bool:
    inside = rect.adjusted(-slack, -slack, slack, slack).contains(point)
    deep = rect.adjusted(slack, slack, -slack, -slack).contains(point)
    return inside and not deep


def test_a_composite_collapses_to_a_box_and_expands_again(window, tmp_path):
    doc = boxed(window)
    scene = window.scene
    open_rect = scene.state_rect("Box")
    title = open_rect.top() + TITLE_H / 2
    choose(right_click(window, open_rect.center().x(), title), "Collapse")
    assert doc.machine.state("Box").collapsed and doc.undo_stack.count() == 1
    closed = scene.state_rect("Box")
    assert closed.width() < open_rect.width() / 2 and closed.center() == open_rect.center()
    assert not scene.state_items["In1"].isVisible() and not scene.state_items["In2"].isVisible()
    # arrows into and out of the hidden states end on the closed box; the one inside is gone
    enter, leave = scene.transition_items["Enter"], scene.transition_items["Leave"]
    assert enter.isVisible() and leave.isVisible()
    assert not scene.transition_items["Inside"].isVisible()
    assert on_border(closed, enter.path().pointAtPercent(1.0))
    assert on_border(closed, leave.path().pointAtPercent(0.0))
    assert enter.label_rect() != leave.label_rect()  # two lanes, not drawn on each other
    window.grab().save(str(tmp_path / "collapsed.png"))
    # a drop into a collapsed composite is refused (its children are out of sight)
    doc.add_state(500, 300, state_id="Late")
    drag(window, state_centre(window, "Late"), (closed.center().x(), closed.bottom() - 8))
    assert doc.machine.parent_of("Late") is None
    # saved as a view flag; opening the file draws it closed
    path = tmp_path / "collapsed.fsc"
    doc.save(path)
    assert 'fsc:collapsed="true"' in path.read_text()
    # double-click on the closed box opens it where it was
    double_click(window, closed.center().x(), closed.bottom() - 10)
    assert not doc.machine.state("Box").collapsed
    assert scene.state_rect("Box") == open_rect and scene.state_items["In1"].isVisible()
    assert scene.transition_items["Inside"].isVisible()
    # the shortcut toggles the selected composite
    doc.select(["Box"])
    window.activateWindow()
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_C, CTRL_SHIFT)
    assert doc.machine.state("Box").collapsed
    doc.undo_stack.undo()
    assert not doc.machine.state("Box").collapsed


def test_a_collapsed_file_opens_closed(make_window, tmp_path):
    first = make_window()
    boxed(first).set_collapsed("Box", True)
    path = tmp_path / "closed.fsc"
    first.document.save(path)
    window = make_window(path)
    assert not window.scene.state_items["In1"].isVisible()
    assert window.scene.state_rect("Box").width() < 300


def pixel_in(window, state_id: str) -> QColor:
    """The colour drawn inside a state's box, away from its text (an exported picture)."""
    image = window.render_image(scale=1.0)
    items = window.scene.items_rect().adjusted(-20, -20, 20, 20)
    rect = window.scene.state_rect(state_id)
    at = QPointF(rect.left() + 12, rect.bottom() - 6) - items.topLeft()
    return image.pixelColor(int(at.x()), int(at.y()))


def test_a_state_is_coloured_from_the_context_menu_and_the_property_browser(window, qtbot):
    doc = boxed(window)
    choose(right_click(window, *state_centre(window, "Free")), "Mint")
    assert doc.machine.state("Free").color == "#cdebd3" and doc.undo_stack.count() == 1
    assert pixel_in(window, "Free").name() == "#cdebd3"
    # the property browser's Colour button opens the colour dialog; OK applies
    doc.select(["Free"])
    browser = window.panels["property_browser"]
    assert browser.state_color.text() == "#cdebd3"
    browser.state_color.click()
    dialog = browser.color_dialog
    assert isinstance(dialog, QColorDialog) and dialog.isVisible()
    dialog.setCurrentColor(QColor("#336699"))
    buttons = dialog.findChild(QDialogButtonBox)
    buttons.button(QDialogButtonBox.StandardButton.Ok).click()
    assert doc.machine.state("Free").color == "#336699" and doc.undo_stack.count() == 2
    assert pixel_in(window, "Free").name() == "#336699"
    assert browser.state_color.text() == "#336699"
    browser.state_color_reset.click()
    assert doc.machine.state("Free").color is None
    doc.undo_stack.undo()
    assert doc.machine.state("Free").color == "#336699"
    QApplication.processEvents()


def test_several_selected_states_take_one_colour_in_one_step(window, tmp_path):
    doc = boxed(window)
    doc.select(["Free", "Box"])
    choose(right_click(window, *state_centre(window, "Free")), "Sand")
    assert {doc.machine.state(i).color for i in ("Free", "Box")} == {"#fbe7b5"}
    assert doc.undo_stack.count() == 1
    doc.set_state_color(["In1"], "#4f6478")  # a dark one: its title is written in white
    window.grab().save(str(tmp_path / "colours.png"))
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert all(s.color is None for s in doc.machine.all_states())


def test_a_collapsed_composite_carries_the_problems_of_what_it_hides(window, qtbot):
    doc = boxed(window)
    doc.set_condition("Inside", "robot.b1 &&")  # an error on the arrow inside Box
    scene = window.scene
    qtbot.waitUntil(lambda: bool(scene.transition_items["Inside"].marks), timeout=8000)
    assert not scene.state_items["Box"].marks
    doc.set_collapsed("Box", True)
    scene.refresh_marks()
    box = scene.state_items["Box"]
    assert any(d.element == "Inside" and d.severity == "error" for d in box.marks)
    assert "error:" in box.toolTip()
    doc.set_collapsed("Box", False)
    scene.refresh_marks()
    assert not any(d.element == "Inside" for d in box.marks)
