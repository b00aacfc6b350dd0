"""Random runs of edits on a random design: each edit is one undo step or refused with nothing
changed; undoing everything gives back the design, redoing everything the edited one; and after
every step the scene shows exactly the model (incremental updates never drift)."""

from __future__ import annotations

import copy
import random

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PySide6.QtCore import QRectF

from fsc.designer.document import Document
from fsc.designer.items import GRID, TITLE_H
from fsc.designer.scene import DiagramScene
from fsc.errors import ModelError
from helpers.machines import random_machine


def random_edit(doc: Document, rng: random.Random) -> None:
    m = doc.machine
    states = [s.id for s in m.all_states()]
    transitions = [t.id for _, t in m.all_transitions()]
    pick = rng.choice
    kind = rng.randrange(13)
    if kind == 0:
        doc.add_state(rng.randrange(-500, 500), rng.randrange(-500, 500),
                      pick(states + [None]) if states else None)
    elif kind == 1 and states:
        doc.move_states({pick(states): (rng.randrange(-900, 900), rng.randrange(-900, 900))},
                        merge_key=pick([None, "drag"]))
    elif kind == 2 and states:
        doc.remove_elements(rng.sample(states + transitions, min(2, len(states))))
    elif kind == 3 and states:
        doc.rename(pick(states), pick(["Renamed", "S1", "9bad", pick(states + transitions)]))
    elif kind == 4 and states:
        doc.add_transition(pick(states), pick(states + [None]), "robot.b0")
    elif kind == 5 and transitions:
        doc.move_transition(pick(transitions), rng.randrange(3))
    elif kind == 6 and transitions:
        doc.set_target(pick(transitions), pick(states + [None]))
    elif kind == 7 and transitions:
        doc.set_condition(pick(transitions), pick(["", "robot.b1", "(("]))
    elif kind == 8 and states:
        doc.reparent_state(pick(states), pick(states + [None]))
    elif kind == 9 and states:
        doc.set_initial(pick(states))
    elif kind == 10 and states:
        doc.set_actions(pick(states), rng.sample(["Kick", "Wait", "GoToPose"], rng.randrange(3)))
    elif kind == 11 and states:
        doc.resize_state(pick(states), rng.choice([None, 300]), rng.choice([None, 200]))
    elif kind == 12 and states:
        data = doc.copy_fragment(rng.sample(states, 1))
        if data:
            doc.paste_fragment(data)


def assert_scene_matches(scene: DiagramScene, doc: Document, fresh: bool = False) -> None:
    """The scene shows the model; ``fresh``: also the very boxes and arrows a fresh drawing
    of the same design has."""
    m = doc.machine
    assert set(scene.state_items) == {s.id for s in m.all_states()}
    assert set(scene.transition_items) == {t.id for _, t in m.all_transitions()}
    for s in m.all_states():
        item = scene.state_items[s.id]
        centre = item.sceneBoundingRect().center()
        box = item.mapRectToScene(item.box())
        if s.is_composite and (s.w is None or s.h is None):
            # drawn to fit its children (around them, not around its centre)
            assert all(box.contains(scene.state_rect(c.id)) for c in s.children), s.id
        elif s.is_composite:
            # its own box, grown upwards only when children sit on its title bar (the
            # title is drawn above them)
            assert (box.left(), box.right(), box.bottom()) == (
                s.x - s.w / 2, s.x + s.w / 2, s.y + s.h / 2), s.id
            title = QRectF(box.left(), s.y - s.h / 2, box.width(), TITLE_H)
            on_title = [scene.state_rect(c.id) for c in s.children
                        if scene.state_rect(c.id).intersects(title)]
            assert box.top() == (min(r.top() for r in on_title) - TITLE_H - GRID if on_title
                                 else s.y - s.h / 2), s.id
        else:
            assert (box.center().x(), box.center().y()) == (s.x, s.y), s.id
        assert centre is not None
        assert item._actions == [a.id for a in s.actions]
    for source, t in m.all_transitions():
        priority = source.transitions.index(t) + 1
        assert scene.transition_items[t.id]._label == f"{t.id} ({priority})"
    assert sorted(i.element_id for i in scene.selectedItems()) == sorted(doc.selected_ids())
    if not fresh:
        return
    # every box and arrow is where a fresh drawing of the same design puts it (the items an
    # edit left alone, or only shifted, too)
    drawn_afresh = DiagramScene(Document(copy.deepcopy(m)))
    for state_id, item in drawn_afresh.state_items.items():
        assert scene.state_items[state_id].extent() == item.extent(), state_id
    for tid, arrow in drawn_afresh.transition_items.items():
        drawn = scene.transition_items[tid].path().boundingRect().getRect()
        want = arrow.path().boundingRect().getRect()
        assert all(abs(a - b) < 1e-6 for a, b in zip(drawn, want, strict=True)), tid


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                 HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 10_000), steps=st.integers(5, 30))
def test_random_edits_undo_redo_and_scene_in_step(qapp, seed, steps):
    rng = random.Random(seed)
    doc = Document(random_machine(rng, n_states=5))
    scene = DiagramScene(doc)
    original = copy.deepcopy(doc.machine)
    for _ in range(steps):
        before = copy.deepcopy(doc.machine)
        count = doc.undo_stack.count()
        try:
            random_edit(doc, rng)
        except ModelError:
            assert doc.machine == before  # refused: nothing changed, nothing pushed
            assert doc.undo_stack.count() == count
        if rng.random() < 0.3:
            doc.select(rng.sample(sorted(scene.state_items), min(2, len(scene.state_items))))
        assert_scene_matches(scene, doc)
    assert_scene_matches(scene, doc, fresh=True)
    edited = copy.deepcopy(doc.machine)
    while doc.undo_stack.canUndo():
        doc.undo_stack.undo()
        assert_scene_matches(scene, doc)
    assert doc.machine == original
    assert_scene_matches(scene, doc, fresh=True)
    while doc.undo_stack.canRedo():
        doc.undo_stack.redo()
    assert doc.machine == edited
    assert_scene_matches(scene, doc, fresh=True)
