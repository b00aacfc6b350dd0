"""The canvas with many states: a drag of a big selection moves one picture of it and lands
as one edit; the items are back, opaque and in place, after the drop, a cancel or an undo."""

from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QGraphicsPixmapItem

from fsc.designer.drag_picture import NO_CONTENTS
from fsc.designer.items import STATE_FILL
from fsc.designer.scene import MANY_MOVING
from fsc.io.fsc_format import save_fsc
from fsc.model import Machine, State, Transition
from helpers.designer_ui import LEFT, NONE, click, drag, vp

COLUMNS = 12


def grid_design(tmp_path, n: int = MANY_MOVING + 20):
    """``n`` plain states in rows (each with a transition to the next) and one apart, far
    to the right, that is not selected."""
    states = [State(f"S{i}", (i % COLUMNS) * 160.0, (i // COLUMNS) * 90.0) for i in range(n)]
    for i, s in enumerate(states[:-1]):
        s.transitions.append(Transition(f"T{i}", f"S{i + 1}", "true"))
    states.append(State("Apart", COLUMNS * 160.0 + 400.0, 0.0))
    states[-2].transitions.append(Transition("TA", "Apart", "true"))  # crosses the selection
    path = tmp_path / "grid.fsc"
    save_fsc(Machine(name="Grid", states=states), path)
    return path


def picture_items(scene):
    return [i for i in scene.items() if isinstance(i, QGraphicsPixmapItem)]


def colour_at(window, x: float, y: float) -> QColor:
    image = window.view.viewport().grab().toImage()
    point = vp(window, x, y)
    return image.pixelColor(point.x(), point.y())


def test_a_drag_of_many_states_moves_a_picture_and_lands_as_one_edit(make_window, tmp_path):
    window = make_window(grid_design(tmp_path))
    window.view.set_zoom(0.5)
    window.view.centerOn(COLUMNS * 80.0, 300.0)
    scene, doc = window.scene, window.document
    selected = [s.id for s in doc.machine.states if s.id != "Apart"]
    doc.select(selected)
    before = {s.id: (s.x, s.y) for s in doc.machine.states}
    drawn_at = scene.state_items["S16"].pos()
    before_pos = {i: item.pos() for i, item in scene.state_items.items()}
    viewport = window.view.viewport()
    start = scene.state_rect("S16").center()
    QTest.mousePress(viewport, LEFT, NONE, vp(window, start.x(), start.y()))
    for i in range(1, 5):
        QTest.mouseMove(viewport, vp(window, start.x() + 10 * i, start.y() + 60 * i))
    # while the mouse moves: one picture of the dragged states wholly in view, those items
    # unseen and not moved; the others (cut by the view's edge, or outside it) move as
    # themselves; the model untouched; the state left out stays as it is
    assert len(picture_items(scene)) == 1
    for state_id in selected:
        item = scene.state_items[state_id]
        assert (item.opacity() == 0.0 and item.pos() == before_pos[state_id]) or (
            item.opacity() == 1.0 and item.pos() == scene.state_rect(state_id).topLeft()
            and item.pos() == before_pos[state_id] + QPointF(40, 240)), state_id
    assert scene.state_items["Apart"].opacity() == 1.0
    assert scene.state_items["S16"].opacity() == 0.0
    assert scene.state_items["S16"].pos() == drawn_at
    assert {s.id: (s.x, s.y) for s in doc.machine.states} == before
    # the picture shows the dragged state where the pointer took it (its fill, not the grid)
    moved = start + QPointF(40, 240)
    body = QPointF(scene.state_rect("S16").left() + 40 + 14, moved.y())
    assert colour_at(window, body.x(), body.y()) == STATE_FILL
    QTest.mouseRelease(viewport, LEFT, NONE, vp(window, moved.x(), moved.y()))

    assert picture_items(scene) == []
    after = {s.id: (s.x, s.y) for s in doc.machine.states}
    assert after["Apart"] == before["Apart"]
    assert all(after[i] == (before[i][0] + 40, before[i][1] + 240) for i in selected)
    for state_id in selected:
        item = scene.state_items[state_id]
        assert item.opacity() == 1.0 and item.isSelected()
        assert item.pos() == scene.state_rect(state_id).topLeft()
    # an arrow among the moved states moved along; the one to the state apart was redrawn
    inside = scene.transition_items["T3"]
    assert inside.opacity() == 1.0
    assert inside.sceneBoundingRect().contains(
        (scene.state_rect("S3").center() + scene.state_rect("S4").center()) / 2)
    across = scene.transition_items["TA"]
    assert across.sceneBoundingRect().intersects(scene.state_rect("Apart"))
    assert doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert {s.id: (s.x, s.y) for s in doc.machine.states} == before
    assert scene.state_items["S16"].pos() == scene.state_rect("S16").topLeft()


def test_states_a_big_drag_brings_into_view_are_drawn_where_they_come_in(make_window,
                                                                           tmp_path):
    """The picture is of what the view shows; the dragged states above the view come into
    it at their new place (they were missing from the canvas until the release)."""
    window = make_window(grid_design(tmp_path))
    view, scene, doc = window.view, window.scene, window.document
    view.set_zoom(1.0)
    view.centerOn(500.0, 700.0)
    seen = view.mapToScene(view.viewport().rect()).boundingRect()
    doc.select([s.id for s in doc.machine.states if s.id != "Apart"])
    above = [i for i in scene.state_items if i != "Apart"
             and scene.state_rect(i).bottom() < seen.top() and seen.left() + 60
             < scene.state_rect(i).center().x() < seen.right() - 60]
    assert above  # rows of the design above the view
    pressed = next(i for i in scene.state_items
                   if seen.adjusted(100, 100, -100, -100).contains(scene.state_rect(i)))
    pressed_y = doc.machine.state(pressed).y
    start = scene.state_rect(pressed).center()
    viewport = view.viewport()
    QTest.mousePress(viewport, LEFT, NONE, vp(window, start.x(), start.y()))
    for i in range(1, 7):
        QTest.mouseMove(viewport, vp(window, start.x(), start.y() + 50 * i))
    assert len(picture_items(scene)) == 1
    assert scene.state_items[pressed].opacity() == 0.0  # in the picture
    came_in = [i for i in above if seen.contains(scene.state_rect(i))]
    assert came_in
    view.viewport().grab().save(str(tmp_path / "brought_into_view.png"))
    for state_id in came_in:
        item = scene.state_items[state_id]
        assert item.opacity() == 1.0 and item.pos() == scene.state_rect(state_id).topLeft()
        body = scene.state_rect(state_id)
        assert colour_at(window, body.left() + 12, body.bottom() - 6) == STATE_FILL
    QTest.mouseRelease(viewport, LEFT, NONE, vp(window, start.x(), start.y() + 300))
    assert picture_items(scene) == []
    assert all(item.opacity() == 1.0 and item.pos() == scene.state_rect(i).topLeft()
               for i, item in scene.state_items.items())
    assert doc.undo_stack.count() == 1
    assert doc.machine.state(pressed).y == pressed_y + 300


def test_escape_during_a_big_drag_puts_every_item_back(make_window, tmp_path):
    window = make_window(grid_design(tmp_path))
    window.view.set_zoom(0.5)
    scene, doc = window.scene, window.document
    window.actions["select_all"].trigger()
    before = {i: item.pos() for i, item in scene.state_items.items()}
    viewport = window.view.viewport()
    start = scene.state_rect("S0").center()
    QTest.mousePress(viewport, LEFT, NONE, vp(window, start.x(), start.y()))
    QTest.mouseMove(viewport, vp(window, start.x() + 100, start.y() + 100))
    assert len(picture_items(scene)) == 1
    QTest.keyClick(viewport, Qt.Key.Key_Escape)
    QTest.mouseRelease(viewport, LEFT, NONE, vp(window, start.x() + 100, start.y() + 100))
    assert picture_items(scene) == []
    assert {i: item.pos() for i, item in scene.state_items.items()} == before
    assert all(item.opacity() == 1.0 for item in scene.transition_items.values())
    assert doc.undo_stack.count() == 0


def pixels_of(window, rect) -> set[int]:
    """The colours the viewport shows inside scene rectangle ``rect``."""
    image = window.view.viewport().grab().toImage()
    box = window.view.mapFromScene(rect).boundingRect()
    return {image.pixel(x, y) for x in range(max(box.left(), 0), min(box.right() + 1,
                                                                     image.width()))
            for y in range(max(box.top(), 0), min(box.bottom() + 1, image.height()))}


def test_far_out_the_scene_draws_the_design_itself_and_follows_every_change(make_window,
                                                                            tmp_path):
    from PySide6.QtWidgets import QGraphicsItem, QGraphicsView

    from fsc.designer.items import SELECTED, SIMPLE_BELOW

    window = make_window(grid_design(tmp_path))
    scene, doc, view = window.scene, window.document, window.view
    view.set_zoom(SIMPLE_BELOW / 1.5)
    view.centerOn(COLUMNS * 80.0, 300.0)
    no_contents = QGraphicsItem.GraphicsItemFlag.ItemHasNoContents
    # far out the items leave the drawing to the scene, which the view keeps as a picture
    assert all(item.flags() & no_contents for item in scene.state_items.values())
    assert view.cacheMode() == QGraphicsView.CacheModeFlag.CacheBackground
    s5 = scene.state_rect("S5")
    assert STATE_FILL.rgba() in pixels_of(window, s5)
    assert SELECTED.rgba() not in pixels_of(window, s5)
    grab_shot = view.viewport().grab()
    grab_shot.save(str(tmp_path / "far_out.png"))
    # a selection, a move and a deletion are drawn at once
    doc.select(["S5"])
    assert SELECTED.rgba() in pixels_of(window, scene.state_rect("S5"))
    old = QRectF(s5)
    doc.move_states({"S5": (doc.machine.state("S5").x, doc.machine.state("S5").y + 45)})
    moved = scene.state_rect("S5")
    assert SELECTED.rgba() in pixels_of(window, moved)
    assert SELECTED.rgba() not in pixels_of(window, old.adjusted(0, 0, 0, -old.height() / 2))
    doc.remove_elements(["S6"])
    assert STATE_FILL.rgba() not in pixels_of(window, scene.state_rect("S7").translated(-160,
                                                                                         0))
    # the items still take the clicks
    s20 = scene.state_rect("S20").center()
    QTest.mouseClick(view.viewport(), LEFT, NONE, vp(window, s20.x(), s20.y()))
    assert doc.selected_ids() == ["S20"]
    assert SELECTED.rgba() in pixels_of(window, scene.state_rect("S20"))
    # zoomed in again the items draw themselves
    view.set_zoom(1.0)
    assert not any(item.flags() & no_contents for item in scene.state_items.values())
    assert view.cacheMode() == QGraphicsView.CacheModeFlag.CacheNone


def test_a_drag_of_a_few_states_over_a_big_design_draws_the_rest_as_one_picture(
        make_window, tmp_path):
    """The states that stay still are drawn from one picture during the drag (their items
    draw nothing, so a step does not repaint the hundreds of boxes the moved ones cross),
    and look the same; the release makes them items again and the move one edit."""
    from fsc.designer.scene import STILL_ABOVE

    window = make_window(grid_design(tmp_path, n=2 * STILL_ABOVE))
    view, scene, doc = window.view, window.scene, window.document
    view.set_zoom(0.3)
    view.centerOn(COLUMNS * 80.0, 600.0)
    doc.select(["S40", "S41"])
    still = scene.state_rect("S64")
    still_at = QPointF(still.left() + 14, still.bottom() - 6)
    assert colour_at(window, still_at.x(), still_at.y()) == STATE_FILL
    before = scene.state_rect("S40")
    assert before.height() <= 40  # (a move up by 50 leaves its place)
    start = before.center()
    viewport = view.viewport()
    QTest.mousePress(viewport, LEFT, NONE, vp(window, start.x(), start.y()))
    for i in range(1, 6):
        QTest.mouseMove(viewport, vp(window, start.x(), start.y() - 10 * i))
    # the still states: items that draw nothing, drawn from the picture where they are
    assert scene.state_items["S64"].flags() & NO_CONTENTS
    assert colour_at(window, still_at.x(), still_at.y()) == STATE_FILL
    assert picture_items(scene) == []  # (no moving picture: the few move as themselves)
    moved = scene.state_rect("S40")
    assert not scene.state_items["S40"].flags() & NO_CONTENTS
    assert scene.state_items["S40"].pos() == moved.topLeft()
    assert colour_at(window, moved.left() + 14, moved.bottom() - 6) == STATE_FILL
    # where it was: the canvas (the picture is of what stays still only)
    assert colour_at(window, before.left() + 14, before.bottom() - 6) != STATE_FILL
    view.viewport().grab().save(str(tmp_path / "few_over_still.png"))
    QTest.mouseRelease(viewport, LEFT, NONE, vp(window, start.x(), start.y() - 50))
    items = [*scene.state_items.values(), *scene.transition_items.values()]
    assert not any(item.flags() & NO_CONTENTS for item in items)
    assert colour_at(window, still_at.x(), still_at.y()) == STATE_FILL
    assert doc.undo_stack.count() == 1
    assert doc.machine.state("S40").y == 3 * 90.0 - 50


def test_a_few_states_dragged_over_a_container_light_it_up_over_the_still_picture(
        make_window, tmp_path):
    from fsc.designer.items import DROP_FILL
    from fsc.designer.scene import STILL_ABOVE

    n = 2 * STILL_ABOVE
    states = [State(f"S{i}", (i % COLUMNS) * 160.0, (i // COLUMNS) * 90.0) for i in range(n)]
    right = COLUMNS * 160.0 + 300.0
    states.append(State("Apart", right, 0.0))
    states.append(State("Box", right + 100.0, 500.0, w=400.0, h=300.0,
                        children=[State("Inner", right + 200.0, 600.0)]))
    path = tmp_path / "box.fsc"
    save_fsc(Machine(name="Box", states=states), path)
    window = make_window(path)
    view, scene, doc = window.view, window.scene, window.document
    view.set_zoom(0.2)
    view.centerOn(1700.0, 600.0)
    box = scene.state_rect("Box")
    doc.select(["Apart"])
    start = scene.state_rect("Apart").center()
    target = QPointF(box.left() + 80, box.bottom() - 60)
    viewport = view.viewport()
    QTest.mousePress(viewport, LEFT, NONE, vp(window, start.x(), start.y()))
    for i in range(1, 6):
        p = start + (target - start) * (i / 5)
        QTest.mouseMove(viewport, vp(window, p.x(), p.y()))
    assert scene.state_items["S30"].flags() & NO_CONTENTS  # (the still picture is up)
    assert scene.state_items["Box"].drop_mark
    assert not scene.state_items["Box"].flags() & NO_CONTENTS  # drawn as itself: it changed
    assert not scene.state_items["Inner"].flags() & NO_CONTENTS  # and so what is over it
    inner = scene.state_rect("Inner")
    assert colour_at(window, inner.left() + 14, inner.bottom() - 6) == STATE_FILL
    view.viewport().grab().save(str(tmp_path / "drop_over_still.png"))
    shown = colour_at(window, box.right() - 20, box.top() + 60)
    expected = QColor(STATE_FILL)  # the drop fill over the container's own
    assert shown != colour_at(window, box.right() + 200, box.top() + 60)
    assert shown.red() >= expected.red() - 40 and DROP_FILL.alpha() > 0
    QTest.mouseRelease(viewport, LEFT, NONE, vp(window, target.x(), target.y()))
    assert "Apart" in [c.id for c in doc.machine.state("Box").children]


def test_a_click_on_a_big_selection_gives_back_the_picture_taken_after_the_press(
        make_window, tmp_path, qtbot):
    """The picture of a big drag is taken once the press has been handled (before the hand
    moves); a click without a move selects the state clicked alone, as before, and leaves
    no picture behind."""
    window = make_window(grid_design(tmp_path))
    window.view.set_zoom(0.5)
    window.view.centerOn(COLUMNS * 80.0, 300.0)
    scene, doc = window.scene, window.document
    window.actions["select_all"].trigger()
    viewport = window.view.viewport()
    start = scene.state_rect("S16").center()
    QTest.mousePress(viewport, LEFT, NONE, vp(window, start.x(), start.y()))
    qtbot.waitUntil(lambda: len(picture_items(scene)) == 1, timeout=2000)
    assert scene.state_items["S16"].opacity() == 0.0
    assert colour_at(window, start.x() - 30, start.y() + 10) == STATE_FILL  # the picture
    QTest.mouseRelease(viewport, LEFT, NONE, vp(window, start.x(), start.y()))
    assert picture_items(scene) == []
    assert all(item.opacity() == 1.0 for item in scene.state_items.values())
    assert all(item.opacity() == 1.0 for item in scene.transition_items.values())
    assert doc.selected_ids() == ["S16"]
    assert doc.undo_stack.count() == 0


def test_far_out_a_few_dragged_states_move_over_the_picture_of_the_rest(make_window,
                                                                         tmp_path):
    """Far out the scene draws the design itself: during a drag of a few states what stays
    still is drawn once, and each step draws the dragged states over it."""
    from PySide6.QtWidgets import QGraphicsView

    from fsc.designer.items import SIMPLE_BELOW
    from fsc.designer.scene import STILL_ABOVE

    window = make_window(grid_design(tmp_path, n=2 * STILL_ABOVE))
    view, scene, doc = window.view, window.scene, window.document
    view.set_zoom(SIMPLE_BELOW / 1.5)
    view.centerOn(COLUMNS * 80.0, 600.0)
    doc.select(["S40"])
    still = scene.state_rect("S64")
    before = scene.state_rect("S40")
    assert STATE_FILL.rgba() in pixels_of(window, still)
    start = before.center()
    viewport = view.viewport()
    QTest.mousePress(viewport, LEFT, NONE, vp(window, start.x(), start.y()))
    for i in range(1, 6):
        QTest.mouseMove(viewport, vp(window, start.x(), start.y() + 100 * i))
    assert view.cacheMode() == QGraphicsView.CacheModeFlag.CacheNone  # (the picture's)
    assert STATE_FILL.rgba() in pixels_of(window, still)  # the rest, from the picture
    moved = scene.state_rect("S40")
    assert moved.top() == before.top() + 500
    assert STATE_FILL.rgba() in pixels_of(window, moved.adjusted(4, 4, -4, -4))
    assert STATE_FILL.rgba() not in pixels_of(window, before.adjusted(4, 4, -4, -4))
    view.viewport().grab().save(str(tmp_path / "far_out_drag.png"))
    QTest.mouseRelease(viewport, LEFT, NONE, vp(window, start.x(), start.y() + 500))
    assert view.cacheMode() == QGraphicsView.CacheModeFlag.CacheBackground
    assert doc.machine.state("S40").y == 3 * 90.0 + 500
    assert STATE_FILL.rgba() in pixels_of(window, still)
    assert STATE_FILL.rgba() not in pixels_of(window, before.adjusted(4, 4, -4, -4))


def test_the_picture_of_what_stays_still_is_taken_after_the_press_and_a_click_gives_it_back(
        make_window, tmp_path, qtbot):
    from fsc.designer.scene import STILL_ABOVE

    window = make_window(grid_design(tmp_path, n=2 * STILL_ABOVE))
    view, scene, doc = window.view, window.scene, window.document
    view.set_zoom(0.3)
    view.centerOn(COLUMNS * 80.0, 600.0)
    viewport = view.viewport()
    start = scene.state_rect("S40").center()
    QTest.mousePress(viewport, LEFT, NONE, vp(window, start.x(), start.y()))
    # before the hand moves: the rest is one picture already, the pressed state itself
    qtbot.waitUntil(lambda: bool(scene.state_items["S64"].flags() & NO_CONTENTS),
                    timeout=2000)
    assert not scene.state_items["S40"].flags() & NO_CONTENTS
    still = scene.state_rect("S64")
    assert colour_at(window, still.left() + 14, still.bottom() - 6) == STATE_FILL
    QTest.mouseRelease(viewport, LEFT, NONE, vp(window, start.x(), start.y()))
    items = [*scene.state_items.values(), *scene.transition_items.values()]
    assert not any(item.flags() & NO_CONTENTS for item in items)
    assert doc.selected_ids() == ["S40"]
    assert doc.undo_stack.count() == 0


def test_a_drop_into_a_composite_after_a_move_of_everything_redraws_what_it_changed(
        make_window, tmp_path, monkeypatch):
    """A move of every state shifts the items as they are; the next structural edit (a drop
    into a composite) draws again only what it changed, and the canvas then is what a fresh
    drawing of the design shows."""
    from fsc.designer.items import StateItem, TransitionItem
    from fsc.designer.scene import DiagramScene

    states = [State(f"S{i}", (i % COLUMNS) * 160.0, (i // COLUMNS) * 90.0)
              for i in range(MANY_MOVING + 20)]
    for i, s in enumerate(states[:-1]):
        s.transitions.append(Transition(f"T{i}", f"S{i + 1}", "true"))
    right = COLUMNS * 160.0 + 300.0
    states.append(State("Box", right, 200.0, w=420.0, h=320.0, initial="Inner",
                        children=[State("Inner", right - 100.0, 180.0)]))
    path = tmp_path / "box.fsc"
    save_fsc(Machine(name="Box", states=states), path)
    window = make_window(path, size=(1400, 900))
    view, scene, doc = window.view, window.scene, window.document
    view.fit()
    window.actions["select_all"].trigger()
    start = scene.state_rect("S5").center()
    drag(window, (start.x(), start.y()), (start.x() + 40.0, start.y() + 80.0))
    moved = doc.machine.find_state("S5")
    assert moved is not None and (moved.x, moved.y) == (5 * 160.0 + 40.0, 80.0)

    synced: list[str] = []
    for cls in (StateItem, TransitionItem):
        def counting(item, scene_, real=cls.sync):
            synced.append(item.element_id)
            real(item, scene_)
        monkeypatch.setattr(cls, "sync", counting)
    s1 = scene.state_rect("S1").center()  # (S0 is initial: kept)
    click(window, s1.x(), s1.y())
    assert doc.selected_ids() == ["S1"]
    inside = scene.state_rect("Box").center() + QPointF(60.0, 60.0)
    viewport = view.viewport()
    QTest.mousePress(viewport, LEFT, NONE, vp(window, s1.x(), s1.y()))
    for i in range(1, 7):
        p = s1 + (inside - s1) * (i / 6)
        QTest.mouseMove(viewport, vp(window, p.x(), p.y()))
    synced.clear()
    QTest.mouseRelease(viewport, LEFT, NONE, vp(window, inside.x(), inside.y()))

    assert doc.machine.parent_of("S1").id == "Box"
    # drawn again: the dropped state, its arrows and the composite around it; not the 120
    # other states and arrows the move before had shifted
    assert {"T0", "T1"} <= set(synced) <= {"S1", "T0", "T1", "Box", "Inner"}
    fresh = DiagramScene(doc)
    for state_id, item in fresh.state_items.items():
        assert scene.state_items[state_id].extent() == item.extent(), state_id
    for tid, arrow in fresh.transition_items.items():
        drawn = scene.transition_items[tid].path().boundingRect()
        want = arrow.path().boundingRect()
        assert all(abs(a - b) < 1e-6
                   for a, b in zip(drawn.getRect(), want.getRect(), strict=True)), tid
