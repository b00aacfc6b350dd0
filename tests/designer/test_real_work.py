"""The canvas for real work: deliberate nesting with a highlighted drop target, arrows that
meet the boxes they point at, composites that keep their children, selection that drags
states and not arrows, zoom limits, and large selections dragged as one piece."""

from __future__ import annotations

import random

from PySide6.QtCore import QPointF
from PySide6.QtTest import QTest
from tests.helpers.machines import random_machine

from fsc.designer.view import MIN_ZOOM
from helpers.designer_ui import LEFT, NONE, drag, state_centre, vp


def composite_with_two(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Box")
    doc.add_state(-80, 40, parent_id="Box", state_id="In1")
    doc.add_state(80, 40, parent_id="Box", state_id="In2")
    doc.resize_state("Box", 400, 300)
    doc.add_state(500, 0, state_id="Free")
    doc.add_state(500, 300, state_id="Other")
    doc.undo_stack.clear()
    return doc


def press_and_move(window, start, end, steps=4):
    viewport = window.view.viewport()
    a, b = vp(window, *start), vp(window, *end)
    QTest.mousePress(viewport, LEFT, NONE, a)
    for i in range(1, steps + 1):
        QTest.mouseMove(viewport, a + (b - a) * (i / steps))
    return b


def test_the_container_that_will_take_a_drop_is_highlighted_and_named(window, tmp_path):
    doc = composite_with_two(window)
    messages = []
    window.scene.message.connect(messages.append)
    window.view.centerOn(250, 50)
    end = press_and_move(window, state_centre(window, "Free"), (0, 100))
    # while the mouse moves, the model is untouched: only the picture follows the pointer
    assert doc.undo_stack.count() == 0
    assert window.scene.state_items["Box"].drop_mark
    assert messages[-1] == "Drop into Box"
    window.grab().save(str(tmp_path / "drop_highlight.png"))
    QTest.mouseRelease(window.view.viewport(), LEFT, NONE, end)
    assert not window.scene.state_items["Box"].drop_mark
    assert doc.machine.parent_of("Free").id == "Box"
    assert doc.undo_stack.count() == 1  # move and nesting: one undo step
    doc.undo_stack.undo()
    assert doc.machine.parent_of("Free") is None
    assert (doc.machine.state("Free").x, doc.machine.state("Free").y) == (500, 0)


def test_a_state_dropped_onto_a_plain_state_goes_back_and_nothing_changes(window):
    doc = composite_with_two(window)
    messages = []
    window.scene.message.connect(messages.append)
    initial = doc.machine.initial
    drag(window, state_centre(window, "Free"), state_centre(window, "In2"))
    assert doc.undo_stack.count() == 0
    assert doc.machine.parent_of("Free") is None
    assert (doc.machine.state("Free").x, doc.machine.state("Free").y) == (500, 0)
    assert window.scene.state_rect("Free").center() == QPointF(500, 0)
    assert doc.machine.initial == initial
    assert "Cannot drop onto In2" in messages[-1]


def test_a_drag_never_changes_an_initial_state(window):
    doc = composite_with_two(window)
    messages = []
    window.scene.message.connect(messages.append)
    assert window.scene.is_initial("In1")  # the first child of Box
    drag(window, state_centre(window, "In1"), (700, 300))
    assert doc.machine.parent_of("In1").id == "Box"
    assert window.scene.is_initial("In1")
    assert "initial state" in messages[-1]
    # the machine's initial state (the first top-level one) does not go into Box either
    drag(window, (0, -140), (0, -120))  # Box's title: Box is the machine's initial state
    assert doc.machine.parent_of("Box") is None
    # a state that is no one's initial moves out freely
    drag(window, state_centre(window, "In2"), (700, 300))
    assert doc.machine.parent_of("In2") is None


def test_select_all_selects_states_and_a_drag_moves_them_even_under_an_arrow(window):
    doc = composite_with_two(window)
    doc.add_transition("Free", "Other")
    doc.add_transition("In1", "Free")
    doc.undo_stack.clear()
    window.actions["select_all"].trigger()
    assert set(doc.selected_ids()) == {"Box", "In1", "In2", "Free", "Other"}
    before = {s.id: (s.x, s.y) for s in doc.machine.all_states()}
    # a rubber band takes arrows too, and a selected arrow is drawn over the states: a press
    # on a selected state where such an arrow passes still drags the selection
    doc.select([*doc.selected_ids(), "T2"])
    arrow = window.scene.transition_items["T2"]  # In1 -> Free, across In2
    on_both = next(p for k in range(100)
                   if (p := arrow.path().pointAtPercent(k / 100)).x() >= 80)
    assert window.scene.state_item_at(on_both).element_id == "In2"
    assert window.scene.itemAt(on_both, window.view.transform()) is arrow
    drag(window, (on_both.x(), on_both.y()), (on_both.x() + 40, on_both.y() + 20))
    after = {s.id: (s.x, s.y) for s in doc.machine.all_states()}
    assert all(after[i] == (x + 40, y + 20) for i, (x, y) in before.items())
    assert doc.undo_stack.count() == 1


def test_zoom_out_after_fit_never_zooms_in(window):
    doc = window.document
    for i in range(60):
        doc.add_state(i * 3000.0, 0.0)
    window.view.fit()
    fitted = window.view.zoom()
    assert fitted >= MIN_ZOOM
    window.actions["zoom_out"].trigger()
    assert window.view.zoom() <= fitted


def test_a_large_selection_moves_as_one_piece_without_redrawing_every_arrow(window):
    machine = random_machine(random.Random(1), n_states=120)
    window._attach(type(window.document)(machine))
    doc = window.document
    window.view.reset_zoom()
    window.actions["select_all"].trigger()
    scene = window.scene
    top = next(s for s in doc.machine.states if not s.children and scene.state_item_at(
        scene.state_rect(s.id).center()).element_id == s.id)
    window.view.centerOn(window.scene.state_rect(top.id).center())
    before = {s.id: (s.x, s.y) for s in doc.machine.all_states()}
    labels = {t: item.label_rect() for t, item in window.scene.transition_items.items()}
    start = state_centre(window, top.id)
    drag(window, start, (start[0] + 60, start[1] + 30))
    after = {s.id: (s.x, s.y) for s in doc.machine.all_states()}
    # the grabbed state snapped to the grid, every other kept its distance to it
    dx, dy = after[top.id][0] - before[top.id][0], after[top.id][1] - before[top.id][1]
    assert after[top.id][0] % 10 == 0 and after[top.id][1] % 10 == 0
    assert abs(dx - 60) <= 10 and abs(dy - 30) <= 10
    assert all(after[i] == (x + dx, y + dy) for i, (x, y) in before.items())
    assert doc.undo_stack.count() == 1
    for tid, item in window.scene.transition_items.items():
        assert item.label_rect() == labels[tid].translated(dx, dy), tid
    doc.undo_stack.undo()
    assert {s.id: (s.x, s.y) for s in doc.machine.all_states()} == before
    for tid, item in window.scene.transition_items.items():
        assert item.label_rect() == labels[tid], tid
    # the scene matches the model after the undo: each box where the model puts it
    for s in doc.machine.all_states():
        item = window.scene.state_items[s.id]
        assert item.mapRectToScene(item.box()).center() == QPointF(s.x, s.y) or s.children



def test_arrows_into_a_large_composite_nearby_end_on_its_border_pointing_in(window, tmp_path):
    doc = window.document
    doc.add_state(0, 0, state_id="Big")
    doc.add_state(-150, 40, parent_id="Big", state_id="Child")
    doc.resize_state("Big", 600, 400)
    doc.add_state(420, 0, state_id="Near")
    for _ in range(3):  # parallel arrows: their control points fall inside Big
        doc.add_transition("Near", "Big")
    doc.add_transition("Big", "Near")
    window.view.centerOn(150, 0)
    window.grab().save(str(tmp_path / "arrows_into_composite.png"))
    big = window.scene.state_rect("Big")
    near = window.scene.state_rect("Near")
    for tid in ("T1", "T2", "T3", "T4"):
        arrow = window.scene.transition_items[tid]
        path = arrow.path()
        into, out_of = (big, near) if tid != "T4" else (near, big)
        tip = path.pointAtPercent(1.0)
        inner = into.adjusted(1, 1, -1, -1)
        assert into.adjusted(-1, -1, 1, 1).contains(tip) and not inner.contains(tip), tid
        # the head points into the box: a step on along it from the tip is inside
        before_tip = path.pointAtPercent(0.97)
        ahead = tip + (tip - before_tip) * 2
        assert into.contains(ahead), tid
        # and the curve runs between the boxes, not under either
        for k in range(1, 20):
            p = path.pointAtPercent(k / 20)
            assert not inner.contains(p) and not out_of.adjusted(1, 1, -1, -1).contains(p), tid


def test_a_composite_drawn_to_fit_grows_only_where_a_child_goes_and_lets_it_out(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Box")  # no size: drawn around its children
    doc.add_state(-60, 40, parent_id="Box", state_id="Stay")
    doc.add_state(60, 120, parent_id="Box", state_id="Leave")
    doc.add_state(-400, 0, state_id="Neighbour")
    doc.undo_stack.clear()
    scene = window.scene
    before = scene.state_rect("Box")
    # a child moved right inside: the box grows to the right only, its left side stays
    drag(window, state_centre(window, "Leave"), (130, 120))  # the pointer in the box
    after = scene.state_rect("Box")
    assert after.left() == before.left() and after.right() > before.right()
    # dragged out: while the mouse moves the box keeps its size, then the child is out
    end = press_and_move(window, state_centre(window, "Leave"), (600, 300))
    assert scene.state_rect("Box") == after
    QTest.mouseRelease(window.view.viewport(), LEFT, NONE, end)
    assert doc.machine.parent_of("Leave") is None
    assert not scene.state_rect("Box").intersects(scene.state_rect("Leave"))
    assert not scene.state_rect("Box").intersects(scene.state_rect("Neighbour"))


def big_design(tmp_path, n=1200):
    from fsc.io.fsc_format import save_fsc

    path = tmp_path / "big.fsc"
    save_fsc(random_machine(random.Random(1), n_states=n), path)
    return path


def test_opening_a_huge_design_shows_progress_and_cancel_keeps_the_open_one(
        window, tmp_path, monkeypatch):
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QProgressDialog, QPushButton

    import fsc.designer.progress as progress

    monkeypatch.setattr(progress, "SHOW_AFTER_S", 0.0)
    window.document.add_state(0, 0, state_id="Mine")
    window.document.undo_stack.setClean()
    seen = []

    def press_cancel():
        dialog = window.findChild(QProgressDialog, "progressDialog")
        seen.append(dialog.labelText())
        dialog.grab().save(str(tmp_path / "opening.png"))
        QTest.mouseClick(dialog.findChild(QPushButton), LEFT)

    QTimer.singleShot(0, press_cancel)
    assert not window.open_file(big_design(tmp_path))
    assert seen and "states" in seen[0]
    assert [s.id for s in window.document.machine.states] == ["Mine"]
    assert set(window.scene.state_items) == {"Mine"}
    assert window.findChild(QProgressDialog, "progressDialog") is None or not \
        window.findChild(QProgressDialog, "progressDialog").isVisible()
    # without Cancel the whole design is drawn
    assert window.open_file(big_design(tmp_path))
    assert len(window.scene.state_items) == 1200


def test_far_out_a_big_design_is_drawn_as_plain_boxes_and_lines(window, tmp_path):
    from fsc.designer.items import SIMPLE_BELOW

    assert window.open_file(big_design(tmp_path, 600))
    window.view.set_zoom(SIMPLE_BELOW / 2)
    far = window.view.viewport().grab()
    far.save(str(tmp_path / "far.png"))
    image = far.toImage()
    # boxes are drawn (not an empty canvas) and no text: few distinct colours
    colours = {image.pixel(x, y) for x in range(0, image.width(), 3)
               for y in range(0, image.height(), 3)}
    assert 3 <= len(colours) <= 40


def test_problems_are_marked_on_the_canvas_not_only_in_the_panel(window, qtbot, tmp_path):
    from fsc.designer.items import ERROR_MARK

    doc = window.document
    doc.add_state(0, 0, state_id="A")
    doc.add_state(300, 0, state_id="B")
    doc.add_state(300, 200, state_id="Lost")  # nothing leads here
    doc.add_transition("A", "B", "robot.b0 &&", transition_id="Broken")
    doc.add_transition("B", "A", "false", transition_id="Never")
    scene = window.scene
    qtbot.waitUntil(lambda: bool(scene.transition_items["Broken"].marks), timeout=5000)
    broken = scene.transition_items["Broken"]
    assert any(d.severity == "error" for d in broken.marks)
    assert "error:" in broken.toolTip()
    qtbot.waitUntil(lambda: any(d.code == "dead-transition"
                                for d in scene.transition_items["Never"].marks), timeout=8000)
    assert scene.state_items["Lost"].marks  # unreachable: a badge on the state
    window.view.centerOn(150, 100)
    shot = window.view.viewport().grab()
    shot.save(str(tmp_path / "marks.png"))
    image = shot.toImage()
    red = sum(1 for x in range(image.width()) for y in range(0, image.height(), 2)
              if image.pixelColor(x, y) == ERROR_MARK)
    assert red > 20  # the broken arrow and its badge are drawn red
    # fixed: the marks go away
    doc.set_condition("Broken", "robot.b0")
    qtbot.waitUntil(lambda: not any(d.severity == "error"
                                    for d in scene.transition_items["Broken"].marks),
                    timeout=5000)


def right_click(window, x, y):
    """A real right-click on the canvas; returns the menu it opened."""
    from PySide6.QtCore import Qt
    from PySide6.QtGui import QContextMenuEvent
    from PySide6.QtWidgets import QApplication, QMenu

    viewport = window.view.viewport()
    at = vp(window, x, y)
    QTest.mouseClick(viewport, Qt.MouseButton.RightButton, NONE, at)
    event = QContextMenuEvent(QContextMenuEvent.Reason.Mouse, at, viewport.mapToGlobal(at))
    QApplication.sendEvent(viewport, event)
    menu = QApplication.activePopupWidget()
    assert isinstance(menu, QMenu)
    return menu


def choose(menu, text):
    action = next(a for a in menu.actions() if a.text().replace("&", "") == text)
    assert action.isEnabled(), text
    menu.close()
    action.trigger()


def test_context_menus_on_states_transitions_and_the_canvas(window, tmp_path):
    doc = window.document
    doc.add_state(0, 0, state_id="A")
    doc.add_state(300, 0, state_id="B")
    doc.add_transition("A", "B", "robot.b0", transition_id="First")
    doc.add_transition("A", "B", "robot.b1", transition_id="Second")
    menu = right_click(window, *state_centre(window, "B"))
    menu.grab().save(str(tmp_path / "state_menu.png"))
    texts = [a.text().replace("&", "") for a in menu.actions() if a.text()]
    assert {"Rename", "Edit Actions…", "Set as Initial State", "Delete"} <= set(texts)
    choose(menu, "Set as Initial State")
    assert doc.machine.initial == "B"
    label = window.scene.transition_items["Second"].label_rect().center()
    menu = right_click(window, label.x(), label.y())
    assert doc.selected_ids() == ["Second"]
    choose(menu, "Raise Priority")
    assert [t.id for t in doc.machine.state("A").transitions] == ["Second", "First"]
    menu = right_click(window, 150, 300)
    choose(menu, "Add State Here")
    added = doc.selected_ids()[0]
    assert (doc.machine.state(added).x, doc.machine.state(added).y) == (150, 300)
    doc.undo_stack.undo()
    assert doc.kind_of(added) is None


def test_make_composite_from_selection_keeps_the_initial_state(window):
    doc = window.document
    doc.add_state(0, 0, state_id="A")
    doc.add_state(300, 0, state_id="B")
    doc.add_state(0, 300, state_id="C")
    doc.add_transition("A", "B")
    doc.select(["A", "B"])
    count = doc.undo_stack.count()
    menu = right_click(window, *state_centre(window, "A"))
    choose(menu, "Make Composite from Selection")
    new = doc.selected_ids()[0]
    assert [c.id for c in doc.machine.state(new).children] == ["A", "B"]
    assert window.scene.is_initial(new) and window.scene.is_initial("A")
    box = window.scene.state_rect(new)
    assert box.contains(window.scene.state_rect("A")) and box.contains(
        window.scene.state_rect("B"))
    assert doc.undo_stack.count() == count + 1
    doc.undo_stack.undo()
    assert doc.machine.parent_of("A") is None and doc.kind_of(new) is None


def test_arrow_labels_show_the_condition_on_demand(window, tmp_path):
    doc = window.document
    doc.add_state(0, 0, state_id="A")
    doc.add_state(400, 0, state_id="B")
    long = "robot.ball.distance < 0.5 && robot.ball.seen && !robot.fallen"
    doc.add_transition("A", "B", long, transition_id="Go")
    arrow = window.scene.transition_items["Go"]
    assert arrow._label == "Go (1)"
    window.actions["labels_condition"].trigger()
    assert arrow._label.startswith("[1] robot.ball.distance") and arrow._label.endswith("…")
    assert long in arrow.toolTip()  # the whole text on hover
    window.actions["labels_both"].trigger()
    assert arrow._label.startswith("Go (1): robot.")
    window.view.centerOn(200, 0)
    window.view.viewport().grab().save(str(tmp_path / "labels.png"))


def test_labels_keep_clear_of_each_other_and_of_titles(window, tmp_path):
    doc = window.document
    doc.add_state(0, 0, state_id="West")
    doc.add_state(400, 0, state_id="East")
    doc.add_state(200, -240, state_id="North")
    doc.add_state(200, 240, state_id="South")
    doc.add_transition("West", "East", transition_id="Across")
    doc.add_transition("North", "South", transition_id="Down")  # both midpoints at (200, 0)
    doc.add_state(700, 0, state_id="Box")
    doc.add_state(700, 80, parent_id="Box", state_id="Kid")
    doc.resize_state("Box", 220, 220)
    doc.add_action("Box", "SearchObject")
    doc.add_action("Box", "TurnHead")
    doc.rename("Box", "AVeryLongContainerName")
    scene = window.scene
    across = scene.transition_items["Across"].label_rect()
    down = scene.transition_items["Down"].label_rect()
    assert not across.intersects(down)
    # a state dropped on a container's title bar lands below it
    doc.add_state(1100, 0, state_id="Late")
    title = scene.state_rect("AVeryLongContainerName")
    drag(window, state_centre(window, "Late"), (title.center().x() + 40, title.top() + 12))
    assert doc.machine.parent_of("Late").id == "AVeryLongContainerName"
    assert scene.state_rect("Late").top() >= scene.state_rect(
        "AVeryLongContainerName").top() + 26
    window.view.centerOn(450, 0)
    window.view.viewport().grab().save(str(tmp_path / "labels_and_titles.png"))


def test_zoom_to_selection_shows_the_selected_states_large(window):
    doc = window.document
    doc.add_state(0, 0, state_id="Here")
    doc.add_state(5000, 3000, state_id="Far")
    window.view.fit()
    doc.select(["Far"])
    window.actions["zoom_selection"].trigger()
    view = window.view
    visible = view.mapToScene(view.viewport().rect()).boundingRect()
    assert visible.contains(window.scene.state_rect("Far"))
    assert not visible.intersects(window.scene.state_rect("Here"))
    assert view.zoom() > 1.0


def test_help_lists_every_shortcut_and_opens_the_guide(window, monkeypatch):
    from PySide6.QtCore import QUrl
    from PySide6.QtGui import QDesktopServices
    from PySide6.QtWidgets import QDialog, QTableWidget

    from fsc.designer import help_menu

    opened: list[QUrl] = []
    monkeypatch.setattr(QDesktopServices, "openUrl", lambda url: opened.append(url) or True)
    titles = [a.text().replace("&", "") for a in window.menuBar().actions()]
    assert titles[-1] == "Help"
    window.actions["shortcuts"].trigger()
    dialog = window.findChild(QDialog, "shortcutsDialog")
    table = dialog.findChild(QTableWidget)
    rows = {table.item(r, 0).text(): table.item(r, 1).text() for r in range(table.rowCount())}
    assert rows["Undo"] and rows["Auto Layout"] == "Ctrl+Shift+L" and "Draw a transition" in \
        rows.values()
    dialog.close()
    window.actions["guide"].trigger()
    assert opened and opened[0].toLocalFile() == str(help_menu.GUIDE)


def test_a_new_design_greets_with_a_hint_not_a_red_error(window, tmp_path):
    assert not any(d.is_error for d in window.document.diagnostics())
    assert "error" not in window.problems_label.text().replace("0 errors", "")
    window.view.centerOn(0, 0)
    window.view.viewport().grab().save(str(tmp_path / "new_design.png"))
    added = window.document.add_state(0, 0)
    window.document.remove_elements([added])
    window.save_as(tmp_path / "empty.fsc")  # a saved empty design is one the checker reports
    assert any(d.code == "no-states" for d in window.document.diagnostics())


def test_code_editor_asks_before_applying_an_error_and_ctrl_enter_beats_the_list(window,
                                                                                  qtbot):
    from PySide6.QtCore import Qt

    doc = window.document
    doc.add_state(0, 0, state_id="A")
    doc.add_state(300, 0, state_id="B")
    doc.add_transition("A", "B", "robot.b0", transition_id="Go")
    asked = []

    def broken(dialog):
        dialog.ask_keep_errors = lambda message: asked.append(message) or len(asked) > 1
        dialog.editor.moveCursor(dialog.editor.textCursor().MoveOperation.End)
        qtbot.keyClicks(dialog.editor, " &&")
        qtbot.keyClick(dialog.editor, Qt.Key.Key_Return, Qt.KeyboardModifier.ControlModifier)
        assert asked and dialog.result() != dialog.DialogCode.Accepted  # No: still editing
        qtbot.keyClick(dialog.editor, Qt.Key.Key_Return, Qt.KeyboardModifier.ControlModifier)
        return dialog.result() == dialog.DialogCode.Accepted  # Yes: applied as it is

    window.exec_dialog = broken
    window.edit_condition("Go")
    assert doc.machine.transition("Go")[1].cond == "robot.b0 &&"


def test_ctrl_enter_applies_with_the_completion_list_open(striker_window, qtbot):
    from PySide6.QtCore import Qt

    window = striker_window
    tid = next(t.id for _, t in window.document.machine.all_transitions() if t.cond)

    def with_the_list_open(dialog):
        dialog.editor.selectAll()
        qtbot.keyClicks(dialog.editor, "robot.ballknown")
        assert dialog.editor.completer.popup().isVisible()
        qtbot.keyClick(dialog.editor, Qt.Key.Key_Return, Qt.KeyboardModifier.ControlModifier)
        return dialog.result() == dialog.DialogCode.Accepted

    window.exec_dialog = with_the_list_open
    window.edit_condition(tid)
    assert window.document.machine.transition(tid)[1].cond == "robot.ballknown"


def test_a_run_shows_the_active_leaf_apart_from_its_active_parent(window, tmp_path):
    from fsc.designer.items import ACTIVE_FILL

    doc = window.document
    doc.add_state(0, 0, state_id="Outer")
    doc.add_state(0, 40, parent_id="Outer", state_id="Inner")
    doc.resize_state("Outer", 400, 300)
    window.scene.show_run(["Outer", "Inner"])
    assert window.scene.state_items["Inner"].run_leaf
    assert not window.scene.state_items["Outer"].run_leaf
    window.view.centerOn(0, 0)
    image = window.view.viewport().grab().toImage()
    window.view.viewport().grab().save(str(tmp_path / "active_leaf.png"))

    def colour_at(x, y):
        return image.pixelColor(window.view.mapFromScene(x, y))

    assert colour_at(0, 40) == ACTIVE_FILL  # the leaf is filled green
    assert colour_at(-150, 110) != ACTIVE_FILL  # its parent is not


def test_align_and_distribute_the_selected_states(window):
    doc = window.document
    for name, x, y in (("A", 0, 0), ("B", 130, 60), ("Wide", 460, -40)):
        doc.add_state(x, y, state_id=name)
    doc.add_action("Wide", "AVeryLongActionNameIndeed")
    doc.select(["A", "B", "Wide"])
    scene = window.scene
    menu = right_click(window, *state_centre(window, "A"))
    arrange = next(a.menu() for a in menu.actions() if a.menu() is not None)
    choose(arrange, "Align Left")
    lefts = {scene.state_rect(i).left() for i in ("A", "B", "Wide")}
    assert len(lefts) == 1
    doc.undo_stack.undo()
    menu = right_click(window, *state_centre(window, "A"))
    arrange = next(a.menu() for a in menu.actions() if a.menu() is not None)
    choose(arrange, "Distribute Horizontally")
    xs = sorted(scene.state_rect(i).center().x() for i in ("A", "B", "Wide"))
    assert xs[1] - xs[0] == xs[2] - xs[1]
    count = doc.undo_stack.count()
    window.actions["undo"].trigger()
    assert doc.undo_stack.index() == count - 1  # one step


def test_export_to_pdf_for_printing(striker_window, tmp_path):
    pdf = tmp_path / "striker.pdf"
    assert striker_window.export_image(pdf)
    data = pdf.read_bytes()
    assert data.startswith(b"%PDF") and b"/Font" in data  # vector text, not a picture


def test_the_overview_frames_the_shown_part_and_a_click_there_goes_there(window, tmp_path):
    doc = window.document
    doc.add_state(0, 0, state_id="Here")
    doc.add_state(4000, 2500, state_id="Far")
    window.view.reset_zoom()
    window.view.centerOn(0, 0)
    window.actions["overview"].trigger()
    overview = window.docks["overview"].widget()
    assert overview.isVisible()
    window.docks["overview"].grab().save(str(tmp_path / "overview.png"))
    shown = overview.shown_rect()
    assert shown.contains(window.scene.state_rect("Here").center())
    QTest.mouseClick(overview.viewport(), LEFT, NONE, overview.mapFromScene(4000, 2500))
    assert window.view.mapToScene(window.view.viewport().rect()).boundingRect().contains(
        window.scene.state_rect("Far").center())


def test_the_guard_proof_waits_while_a_drag_is_under_way(window):
    from fsc.analysis import PENDING
    from fsc.diagnostics import note

    doc = window.document
    doc.add_state(0, 0, state_id="A")
    emitted = []
    doc.diagnosticsChanged.connect(lambda: emitted.append(1))
    doc._diagnostics = [note("more to prove", code=PENDING)]
    viewport = window.view.viewport()
    QTest.mousePress(viewport, LEFT, NONE, vp(window, 300, 300))
    doc._prove_more()
    assert emitted == []  # not during the drag
    QTest.mouseRelease(viewport, LEFT, NONE, vp(window, 300, 300))
    doc._prove_more()
    assert emitted == [1]
