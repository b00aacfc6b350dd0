"""Regressions found by using the designer as a student does in the first hour (round 2):
each test drives the real widgets (toolbar buttons, the toolbox drop, keys on the focused
widget, the clipboard, the property browser's fields)."""

from __future__ import annotations

from PySide6.QtCore import QPoint, Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QToolBar

from fsc.designer.toolbox import tool_mime_data
from fsc.designer.view import DiagramView
from helpers.designer_ui import click, send_drop, state_centre


def toolbar_button(window, key: str):
    bar = window.findChild(QToolBar, "mainToolbar")
    return bar.widgetForAction(window.actions[key])


def test_toolbar_undo_keeps_its_width_and_names_the_command_in_its_tooltip(window, qtbot):
    doc = window.document
    undo, redo = toolbar_button(window, "toolbar_undo"), toolbar_button(window, "toolbar_redo")
    assert undo is not None and not undo.isEnabled()
    width = undo.width()
    doc.add_state(0, 0, state_id="AVeryLongStateNameIndeed")
    assert undo.isEnabled() and undo.text() == "Undo"
    assert undo.width() == width  # the tools after it do not jump
    assert "Add state AVeryLongStateNameIndeed" in undo.toolTip()
    # the menu keeps the descriptive text
    assert "AVeryLongStateNameIndeed" in window.actions["undo"].text()
    QTest.mouseClick(undo, Qt.MouseButton.LeftButton)
    assert doc.machine.states == []
    assert redo.isEnabled() and redo.text() == "Redo"
    QTest.mouseClick(redo, Qt.MouseButton.LeftButton)
    assert [s.id for s in doc.machine.states] == ["AVeryLongStateNameIndeed"]


def test_status_bar_problem_count_says_one_warning_not_one_warnings(window, qtbot):
    window.document.add_state(0, 0, state_id="A")
    window.document.add_state(300, 0, state_id="Lonely")  # unreachable: one warning
    # the count follows the edits after a short pause
    qtbot.waitUntil(lambda: window.problems_label.text() == "0 errors, 1 warning")
    window.document.remove_elements(["Lonely"])
    qtbot.waitUntil(lambda: window.problems_label.text() == "No problems")


def test_after_a_toolbox_drop_the_keys_act_on_the_new_state(window, qtbot):
    """The Properties Id field had the focus; Delete went to it and the dropped state stayed."""
    doc = window.document
    send_drop(window, 0, 0, tool_mime_data("state"))
    first = doc.selected_ids()[0]
    browser = window.panels["property_browser"]
    click_on = browser.state_id
    QTest.mouseClick(click_on, Qt.MouseButton.LeftButton)  # the user looks at the Id field
    assert click_on.hasFocus()
    send_drop(window, 300, 0, tool_mime_data("state"))
    second = doc.selected_ids()[0]
    assert second != first
    assert window.statusBar().currentMessage() == f"Added state {second} (F2 renames it)"
    assert isinstance(QApplication.focusWidget(), DiagramView)
    QTest.keyClick(QApplication.focusWidget(), Qt.Key.Key_Delete)
    assert doc.kind_of(second) is None and doc.kind_of(first) == "state"


def test_toolbox_click_adds_a_state_and_gives_the_canvas_the_keys(window):
    window.find_edit.setFocus()
    QTest.mouseClick(window.toolbox.state_button, Qt.MouseButton.LeftButton)
    added = window.document.selected_ids()
    assert len(added) == 1 and window.document.kind_of(added[0]) == "state"
    assert window.view.hasFocus()


def test_f2_renames_the_selected_state_inline(striker_window):
    w = striker_window
    x, y = state_centre(w, "KickState")
    click(w, x, y)
    QTest.keyClick(w.view.viewport(), Qt.Key.Key_F2)
    assert w.scene.rename_editor is not None
    QTest.keyClicks(w.view.viewport(), "Shoot")
    QTest.keyClick(w.view.viewport(), Qt.Key.Key_Return)
    assert w.document.kind_of("Shoot") == "state" and w.document.kind_of("KickState") is None
    # nothing selected: F2 says what to do instead of doing nothing
    w.document.select([])
    QTest.keyClick(w.view.viewport(), Qt.Key.Key_F2)
    assert w.scene.rename_editor is None
    assert "Select one" in w.statusBar().currentMessage()


def make_composite(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Outer")
    doc.add_state(0, 40, parent_id="Outer", state_id="Inner")
    doc.add_state(400, 0, state_id="Other")
    doc.add_transition("Inner", "Other", "", transition_id="Leave")
    return doc


def test_a_copied_child_is_pasted_into_the_same_container(window):
    """It used to land at top level, drawn over its container's border."""
    doc = make_composite(window)
    x, y = state_centre(window, "Inner")
    click(window, x, y)
    assert doc.selected_ids() == ["Inner"]
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_C, Qt.KeyboardModifier.ControlModifier)
    QTest.keyClick(window.view.viewport(), Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    pasted = doc.selected_ids()
    assert len(pasted) == 1 and pasted[0] != "Inner"
    assert doc.machine.parent_of(pasted[0]).id == "Outer"
    assert window.statusBar().currentMessage() == f"Pasted {pasted[0]} into Outer"
    # drawn inside the container, which grew to hold it
    outer = window.scene.state_rect("Outer")
    assert outer.contains(window.scene.state_rect(pasted[0]))
    # the copy's transition to a state left behind was dropped; the original keeps its own
    assert doc.machine.state(pasted[0]).transitions == []
    window.actions["undo"].trigger()
    assert [c.id for c in doc.machine.state("Outer").children] == ["Inner"]


def test_a_pasted_top_level_state_stays_top_level(window):
    doc = make_composite(window)
    doc.select(["Other"])
    assert window.copy()
    pasted = window.paste()
    assert doc.machine.parent_of(pasted[0]) is None


def test_pasting_after_the_container_is_gone_goes_to_top_level(window):
    doc = make_composite(window)
    doc.select(["Inner"])
    assert window.copy()
    doc.remove_elements(["Outer"])
    pasted = window.paste()
    assert len(pasted) == 1 and doc.machine.parent_of(pasted[0]) is None


def test_problems_of_a_pasted_state_carry_no_line_from_the_clipboard(striker_window, qtbot):
    """A pasted, unreachable state was reported at "3:3", a line of the clipboard's text."""
    w = striker_window
    w.document.select(["KickState"])
    assert w.copy()
    pasted = w.paste()[0]
    w.document.remove_elements(["BallKnownT", "CloseEnoughT"])  # nothing reaches the copy
    found = [d for d in w.document.diagnostics() if d.element == pasted]
    assert found, "the pasted state is unreachable: the checker says so"
    assert all(d.line is None for d in found)


def test_enter_in_the_empty_action_filter_is_ok(striker_window, qtbot):
    w = striker_window
    seen = []

    def run(dialog):
        dialog.show()
        QTest.keyClicks(dialog.filter_edit, "LookAt")
        QTest.keyClick(dialog.filter_edit, Qt.Key.Key_Return)  # adds LookAtBall
        seen.append(dialog.actions())
        QTest.keyClick(dialog.filter_edit, Qt.Key.Key_Return)  # empty: OK
        return dialog.result() == dialog.DialogCode.Accepted

    w.exec_dialog = run
    w.edit_actions("KickState")
    assert seen == [["Kick", "LookAtBall"]]
    assert [a.id for a in w.document.machine.state("KickState").actions] == ["Kick",
                                                                           "LookAtBall"]


def test_save_and_export_dialogs_propose_a_fitting_file_name(window, striker_window, tmp_path):
    window.document.set_machine_name("Goalie")
    assert window.proposed_path().name == "Goalie.fsc"
    window.document.set_machine_name("my robot!")
    assert window.proposed_path().name == "untitled.fsc"
    # an exported image is offered beside the design, never under the design's own name
    proposed = striker_window.proposed_path(".png")
    assert proposed.name == "striker.png"
    assert proposed.parent == striker_window.document.path.parent


def test_toolbar_keeps_its_tools_in_place_while_editing(window):
    """The Zoom In button did shift right whenever the undo text grew."""
    bar = window.findChild(QToolBar, "mainToolbar")
    zoom = bar.widgetForAction(window.actions["zoom_in"])
    before = zoom.mapTo(window, QPoint(0, 0))
    for i in range(3):
        window.document.add_state(i * 200, 0, state_id=f"StateWithAQuiteLongName{i}")
    QApplication.processEvents()
    assert zoom.mapTo(window, QPoint(0, 0)) == before


def test_a_refused_inline_rename_keeps_the_typed_text_for_correction(striker_window):
    """Typing a condition into a label's rename editor by mistake lost it on Enter."""
    w = striker_window
    doc = w.document
    label = w.scene.transition_items["BallKnownT"].label_rect().center()
    QTest.mouseDClick(w.view.viewport(), Qt.MouseButton.LeftButton,
                      Qt.KeyboardModifier.NoModifier, w.view.mapFromScene(label))
    viewport = w.view.viewport()
    QTest.keyClicks(viewport, "robot.ballknown")
    QTest.keyClick(viewport, Qt.Key.Key_Return)
    editor = w.scene.rename_editor
    assert editor is not None and editor.text() == "robot.ballknown"
    assert "not a valid" in w.statusBar().currentMessage()
    assert doc.kind_of("BallKnownT") == "transition" and doc.undo_stack.count() == 0
    # corrected in place, Enter renames
    QTest.keyClick(viewport, Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
    QTest.keyClicks(viewport, "SeesBallT")
    QTest.keyClick(viewport, Qt.Key.Key_Return)
    assert w.scene.rename_editor is None
    assert doc.kind_of("SeesBallT") == "transition" and doc.kind_of("BallKnownT") is None


def choose(qtbot, combo, text: str) -> None:
    """Pick an entry of a combo box as a user does: open its list, click the entry."""
    QTest.mouseClick(combo, Qt.MouseButton.LeftButton)
    view = combo.view()
    qtbot.waitUntil(view.isVisible)
    row = combo.findText(text)
    assert row >= 0, f"{text!r} is not offered"
    # the open list ignores a click right after it opened (Qt's guard against a press that
    # opened it being taken as a choice): wait as long as a user would
    qtbot.wait(QApplication.doubleClickInterval() + 50)
    rect = view.visualRect(combo.model().index(row, 0))
    QTest.mouseClick(view.viewport(), Qt.MouseButton.LeftButton,
                     Qt.KeyboardModifier.NoModifier, rect.center())
    qtbot.waitUntil(lambda: not view.isVisible())


def test_the_property_browser_moves_a_state_into_a_container_and_out(window, qtbot):
    doc = make_composite(window)
    browser = window.panels["property_browser"]
    click(window, *state_centre(window, "Other"))
    combo = browser.state_parent
    offered = [combo.itemText(i) for i in range(combo.count())]
    assert offered == ["(top level)", "Inner", "Outer"]
    choose(qtbot, combo, "Outer")
    assert [c.id for c in doc.machine.state("Outer").children] == ["Inner", "Other"]
    scene = window.scene
    assert scene.state_rect("Outer").contains(scene.state_rect("Other"))
    assert not scene.state_rect("Other").intersects(scene.state_rect("Inner"))
    assert doc.undo_stack.count() == 5  # one step
    # a state cannot go into its own descendants: they are not offered
    doc.select(["Outer"])
    assert [combo.itemText(i) for i in range(combo.count())] == ["(top level)"]
    # and back out: beside the container, not over it
    doc.select(["Other"])
    choose(qtbot, combo, "(top level)")
    assert doc.machine.parent_of("Other") is None
    assert not scene.state_rect("Outer").intersects(scene.state_rect("Other"))
    # the last child out: its container shrinks to a plain state, still clear of it
    doc.select(["Inner"])
    choose(qtbot, combo, "(top level)")
    assert not doc.machine.state("Outer").is_composite
    for other in ("Outer", "Other"):
        assert not scene.state_rect(other).intersects(scene.state_rect("Inner")), other
    window.actions["undo"].trigger()
    window.actions["undo"].trigger()
    assert doc.machine.parent_of("Other").id == "Outer"
    assert doc.machine.parent_of("Inner").id == "Outer"


def test_escape_cancels_a_half_drawn_transition_then_puts_the_pointer_back(striker_window):
    w = striker_window
    toolbox = w.toolbox
    QTest.mouseClick(toolbox.transition_button, Qt.MouseButton.LeftButton)
    assert w.scene.mode == w.scene.TRANSITION
    click(w, *state_centre(w, "KickState"))  # the source; the target is still to come
    assert "click the target" in w.statusBar().currentMessage()
    viewport = w.view.viewport()
    QTest.keyClick(viewport, Qt.Key.Key_Escape)
    assert w.scene.mode == w.scene.TRANSITION  # first Escape: the half-drawn one goes
    click(w, *state_centre(w, "GoToBallState"))  # a new source, not a target
    assert len(list(w.document.machine.all_transitions())) == 3
    QTest.keyClick(viewport, Qt.Key.Key_Escape)
    QTest.keyClick(viewport, Qt.Key.Key_Escape)
    assert w.scene.mode == w.scene.SELECT
    assert toolbox.pointer_button.isChecked()


def test_on_a_laptop_screen_the_canvas_keeps_its_room(make_window, qtbot):
    """At 1280x720 the Run panel's buttons made the right dock ~450 px wide, and the
    Problems/Build dock ran under the side panels too, leaving them a few rows."""
    w = make_window(size=(1280, 720))
    qtbot.waitUntil(lambda: w.docks["run"].width() > 0)
    assert w.docks["run"].widget().minimumSizeHint().width() <= 340
    assert w.docks["property_browser"].width() <= 360
    assert w.view.width() >= 600
    # the side panels run the full height; Problems and Build sit under the canvas only
    problems = w.docks["problems"].geometry()
    assert w.docks["property_browser"].geometry().bottom() > problems.top()
    assert w.docks["object_browser"].geometry().bottom() > problems.top()
    assert problems.left() >= w.view.mapTo(w, QPoint(0, 0)).x() - 10


def test_ctrl_equals_zooms_in_like_ctrl_plus(striker_window, qtbot):
    w = striker_window
    w.view.setFocus()
    before = w.view.zoom()
    QTest.keyClick(w.view.viewport(), Qt.Key.Key_Equal, Qt.KeyboardModifier.ControlModifier)
    assert w.view.zoom() > before
    zoomed = w.view.zoom()
    QTest.keyClick(w.view.viewport(), Qt.Key.Key_Plus, Qt.KeyboardModifier.ControlModifier)
    assert w.view.zoom() > zoomed


def test_an_arrow_crossing_an_unrelated_state_goes_behind_it_unless_selected(window):
    from PySide6.QtCore import QPointF

    from fsc.designer.items import StateItem, TransitionItem

    doc = window.document
    doc.add_state(0, 0, state_id="A")
    doc.add_state(600, 0, state_id="B")
    doc.add_state(300, 0, state_id="InTheWay")
    doc.add_transition("A", "B", transition_id="Across")
    scene = window.scene
    middle = scene.state_rect("InTheWay").center() + QPointF(0, 2)  # on the arrow

    def top(point):
        return next(i for i in scene.items(point) if isinstance(i, (StateItem, TransitionItem)))

    assert top(middle).element_id == "InTheWay"  # the state's text stays readable
    # and the arrow's label moved along the arrow to where it is not covered
    label = scene.transition_items["Across"].label_rect()
    assert not label.intersects(scene.state_rect("InTheWay"))
    assert top(label.center()).element_id == "Across"
    doc.select(["Across"])
    assert top(middle).element_id == "Across"  # the one being edited is never hidden
    doc.select([])
    assert top(middle).element_id == "InTheWay"
    # moving the state out of the way puts the label back in the middle
    doc.move_states({"InTheWay": (300, 300)})
    label = scene.transition_items["Across"].label_rect()
    assert abs(label.center().x() - 300) < 1


def test_an_arrow_leaving_a_child_is_drawn_over_its_container(window):
    from fsc.designer.items import StateItem, TransitionItem

    make_composite(window)
    scene = window.scene
    path = scene.transition_items["Leave"].path()
    outer, inner = scene.state_rect("Outer"), scene.state_rect("Inner")
    inside = next(p for p in (path.pointAtPercent(t / 50) for t in range(51))
                  if outer.contains(p) and not inner.adjusted(-4, -4, 4, 4).contains(p))
    found = [i for i in scene.items(inside) if isinstance(i, (StateItem, TransitionItem))]
    assert found[0].element_id == "Leave"


def test_an_exported_image_has_no_editing_grid(striker_window, tmp_path):
    from PySide6.QtGui import QColor, QImage

    w = striker_window
    assert w.export_image(tmp_path / "d.png")
    image = QImage(str(tmp_path / "d.png"))
    # the top rows are margin above the states: vertical grid lines would cross them
    margin = {image.pixelColor(x, y).name() for x in range(image.width()) for y in (1, 3)}
    assert margin == {QColor("white").name()}  # the canvas's grid lines stay in the editor
    svg = (tmp_path / "d.svg")
    assert w.export_image(svg)
    assert "#eceef1" not in svg.read_text().lower()  # the grid's colour


def test_the_label_of_an_arrow_from_a_child_to_its_container_stays_readable(window):
    """Drawn under the child, the short arrow's label vanished."""
    from fsc.designer.items import StateItem, TransitionItem

    doc = make_composite(window)
    doc.add_state(0, 140, parent_id="Outer", state_id="Low")
    doc.add_transition("Inner", "Outer", transition_id="Up")
    doc.add_transition("Outer", "Low", transition_id="Down")
    scene = window.scene
    for tid in ("Up", "Down"):
        label = scene.transition_items[tid].label_rect()
        found = [i for i in scene.items(label.center())
                 if isinstance(i, (StateItem, TransitionItem))]
        assert found[0].element_id == tid
    # across the narrowest gap to the container's border, not through the sibling
    up = scene.transition_items["Up"].path().boundingRect()
    assert not up.intersects(scene.state_rect("Low"))
    assert scene.state_rect("Outer").contains(up.center())
    down = scene.transition_items["Down"].path().boundingRect()
    assert not down.intersects(scene.state_rect("Inner"))


def test_the_run_panel_note_about_no_fields_is_read_whole(window, qtbot):
    from PySide6.QtWidgets import QLabel

    window.docks["run"].raise_()
    panel = window.docks["run"].widget()
    # the controls are made once the panel is on screen
    qtbot.waitUntil(lambda: panel.findChild(QLabel, "runNoFields") is not None)
    note = panel.findChild(QLabel, "runNoFields")
    qtbot.waitUntil(note.isVisible)
    scroll = panel.fields_scroll
    assert note.width() <= scroll.viewport().width()
    assert not scroll.horizontalScrollBar().isVisible()


def test_double_click_on_a_state_with_an_arrow_under_it_renames_the_state(window):
    from PySide6.QtCore import QPointF

    from helpers.designer_ui import double_click

    doc = window.document
    doc.add_state(0, 0, state_id="A")
    doc.add_state(600, 0, state_id="B")
    doc.add_state(300, 0, state_id="InTheWay")
    doc.add_transition("A", "B", transition_id="Across")
    opened = []
    window.scene.transitionActivated.disconnect()
    window.scene.transitionActivated.connect(opened.append)
    item = window.scene.state_items["InTheWay"]
    title = item.mapRectToScene(item.title_rect()).center()
    assert window.scene.transition_items["Across"].path().intersects(
        window.scene.state_rect("InTheWay"))
    on_arrow = QPointF(title.x(), 0)  # the arrow runs under the title here
    double_click(window, on_arrow.x(), on_arrow.y())
    assert opened == []
    editor = window.scene.rename_editor
    assert editor is not None and editor.element_id == "InTheWay"


def test_a_composite_size_shows_auto_and_typing_one_side_keeps_the_other(window):
    doc = make_composite(window)
    browser = window.panels["property_browser"]
    item = window.scene.state_items["Outer"]
    title = item.mapRectToScene(item.title_rect()).center()
    click(window, title.x(), title.y())
    assert doc.selected_ids() == ["Outer"]
    assert browser.state_w.text() == "auto" and browser.state_h.text() == "auto"
    drawn = window.scene.state_rect("Outer")
    count = doc.undo_stack.count()
    # tabbing through the fields changes nothing and complains about nothing
    browser.state_w.setFocus()
    QTest.keyClick(browser.state_w, Qt.Key.Key_Tab)
    QTest.keyClick(browser.state_h, Qt.Key.Key_Tab)
    assert doc.undo_stack.count() == count and browser.message.text() == ""
    # a width typed: the height stays as drawn (it used to be refused as 0)
    browser.state_w.setFocus()
    browser.state_w.selectAll()
    QTest.keyClicks(browser.state_w, "400")
    QTest.keyClick(browser.state_w, Qt.Key.Key_Return)
    outer = doc.machine.state("Outer")
    assert (outer.w, outer.h) == (400, drawn.height())
    assert window.scene.state_rect("Outer").width() == 400


def test_double_click_on_a_condition_problem_opens_the_code_editor_on_it(striker_window,
                                                                          qtbot):
    w = striker_window
    w.document.set_condition("BallKnownT", "robot.ballknwn")  # a typo: unknown field
    panel = w.panels["problems"]
    qtbot.waitUntil(lambda: any(d.element == "BallKnownT" for d in panel.diagnostics()))
    model = panel.view.model()
    row = next(r for r in range(model.rowCount())
               if "ballknwn" in model.index(r, 3).data())
    seen = []

    def run(dialog):
        dialog.show()
        seen.append((dialog.condition(), dialog.message.text()))
        QTest.keyClick(dialog.editor, Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
        QTest.keyClicks(dialog.editor, "robot.ballknown")  # corrected, then OK
        return True

    w.exec_dialog = run
    w.docks["problems"].raise_()
    qtbot.waitUntil(panel.view.isVisible)
    rect = panel.view.visualRect(model.index(row, 3))
    assert not rect.isEmpty()
    # the first click selects the row (and the transition), the second opens it
    QTest.mouseClick(panel.view.viewport(), Qt.MouseButton.LeftButton,
                     Qt.KeyboardModifier.NoModifier, rect.center())
    assert w.document.selected_ids() == ["BallKnownT"] and seen == []
    QTest.mouseDClick(panel.view.viewport(), Qt.MouseButton.LeftButton,
                      Qt.KeyboardModifier.NoModifier, rect.center())
    assert w.document.selected_ids() == ["BallKnownT"]
    assert seen and seen[0][0] == "robot.ballknwn" and "ballknwn" in seen[0][1]
    assert w.document.machine.transition("BallKnownT")[1].cond == "robot.ballknown"
    qtbot.waitUntil(lambda: not any(d.element == "BallKnownT" for d in panel.diagnostics()))
