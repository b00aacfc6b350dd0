"""Arrows routed around states: View > Route Arrows Around States (and auto layout) draws an
arrow that would cross a state around it; the route holds until one of its ends moves
(nothing is routed while dragging)."""

from __future__ import annotations

import random

from PySide6.QtCore import QPointF

from helpers.designer_ui import drag, ends_and_around, state_centre
from helpers.machines import random_machine


def crossing(scene, tid: str) -> set[str]:
    """The states (not its ends nor their containers) the arrow's drawn curve runs through."""
    item = scene.transition_items[tid]
    source, transition = scene.transition_info(tid)[:2]
    if transition.target is None or not scene.has_state(transition.target):
        return set()  # a stub
    ends = {scene.shown_id(source.id), scene.shown_id(transition.target)}
    exempt = ends_and_around(scene, ends)
    path = item.path()
    hit = set()
    for step in range(1, 200):
        point = path.pointAtPercent(step / 200)
        for state_id in scene.state_items:
            if state_id not in exempt and not scene.is_hidden(state_id) \
                    and scene.state_rect(state_id).adjusted(2, 2, -2, -2).contains(point):
                hit.add(state_id)
    return hit


def on_border(rect, point: QPointF) -> bool:
    return rect.adjusted(-1.5, -1.5, 1.5, 1.5).contains(point) and not rect.adjusted(
        1.5, 1.5, -1.5, -1.5).contains(point)


def test_route_arrows_takes_an_arrow_round_the_state_in_its_way(window, tmp_path):
    doc = window.document
    doc.add_state(0, 0, state_id="A")
    doc.add_state(300, 0, state_id="Middle")
    doc.add_state(600, 0, state_id="C")
    doc.add_transition("A", "C", "robot.b0", transition_id="Over")
    doc.add_transition("A", "Middle", "robot.b1", transition_id="Near")
    scene = window.scene
    assert crossing(scene, "Over") == {"Middle"}
    window.actions["route_arrows"].trigger()
    assert crossing(scene, "Over") == set()
    over = scene.transition_items["Over"]
    assert on_border(scene.state_rect("A"), over.path().pointAtPercent(0.0))
    assert on_border(scene.state_rect("C"), over.path().pointAtPercent(1.0))
    assert not scene.label_hidden(over.label_rect(), -5.0)  # its label is readable
    assert "Near" not in scene._routes  # a clear arrow keeps its usual curve
    window.view.centerOn(300, 0)
    window.view.viewport().grab().save(str(tmp_path / "routed.png"))
    # moving an end drops the route (no routing while dragging); routing again finds it
    drag(window, state_centre(window, "C"), (600, 40))
    assert "Over" not in scene._routes and crossing(scene, "Over") == {"Middle"}
    window.actions["route_arrows"].trigger()
    assert crossing(scene, "Over") == set()


def test_auto_layout_routes_the_arrows_that_would_cross_states(window):
    machine = random_machine(random.Random(3), n_states=40)
    window._attach(type(window.document)(machine))
    scene = window.scene
    window.actions["auto_layout"].trigger()
    assert scene._routes, "auto layout routed arrows"
    crossed = [t for t in scene.transition_items if scene.transition_items[t].isVisible()
               and crossing(scene, t)]
    scene._routes.clear()
    for item in scene.transition_items.values():
        item.sync(scene)
    unrouted = [t for t in scene.transition_items if scene.transition_items[t].isVisible()
                and crossing(scene, t)]
    assert len(crossed) < len(unrouted) / 2, (len(crossed), len(unrouted))
