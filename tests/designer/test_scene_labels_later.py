"""A big batch of arrows (opening a big design, undoing a move of many states) is drawn with
the labels at their home spot; the search for free places runs in slices afterwards and
ends with every label where drawing them one by one puts it."""

from __future__ import annotations

import random

from fsc.designer.document import Document
from fsc.designer.scene import DiagramScene
from fsc.io.fsc_format import save_fsc
from helpers.machines import random_machine


def labels(scene: DiagramScene) -> dict[str, tuple]:
    return {tid: (arrow.label_rect().getRect(), arrow.zValue(), arrow.boundingRect().getRect())
            for tid, arrow in scene.transition_items.items()}


def scramble(doc: Document) -> None:
    """Move every other top-level state on its own: many arrows are drawn again."""
    rng = random.Random(7)
    doc.move_states({s.id: (s.x + rng.choice((-260.0, 190.0)), s.y + rng.choice((-150, 120)))
                     for s in doc.machine.states[::2]})


def test_labels_placed_later_end_where_they_are_placed_at_once(qapp, qtbot, monkeypatch):
    machine = random_machine(random.Random(3), n_states=400)
    at_once_doc, later_doc = Document(machine), Document(random_machine(random.Random(3),
                                                                        n_states=400))
    assert sum(len(s.transitions) for s in machine.all_states()) \
        > DiagramScene.LABELS_LATER_ABOVE
    later = DiagramScene(later_doc)
    with monkeypatch.context() as patch:
        patch.setattr(DiagramScene, "LABELS_LATER_ABOVE", 10 ** 9)
        at_once = DiagramScene(at_once_doc)
        assert not at_once._unplaced
        expected_open = labels(at_once)

    # the big design is drawn with its labels at home; some of them do move once placed
    assert later._unplaced
    assert labels(later) != expected_open
    qtbot.waitUntil(lambda: not later._unplaced, timeout=20_000)  # the event loop's slices
    assert labels(later) == expected_open

    with monkeypatch.context() as patch:
        patch.setattr(DiagramScene, "LABELS_LATER_ABOVE", 10 ** 9)
        scramble(at_once_doc)
        at_once_doc.undo_stack.undo()
        expected_undo = labels(at_once)
    scramble(later_doc)
    assert later._unplaced
    later.place_labels()
    later_doc.undo_stack.undo()
    assert later._unplaced
    qtbot.waitUntil(lambda: not later._unplaced, timeout=20_000)
    assert labels(later) == expected_undo


def test_a_small_redraw_places_labels_at_once(qapp):
    doc = Document(random_machine(random.Random(5), n_states=30))
    scene = DiagramScene(doc)
    assert not scene._unplaced
    before = labels(scene)
    doc.move_states({s.id: (s.x + 40.0, s.y) for s in doc.machine.states[:3]})
    assert not scene._unplaced
    doc.undo_stack.undo()
    assert not scene._unplaced and labels(scene) == before


def test_an_export_places_the_waiting_labels_first(qapp):
    scene = DiagramScene(Document(random_machine(random.Random(3), n_states=400)))
    assert scene._unplaced
    scene.exporting = True
    assert not scene._unplaced
    scene.exporting = False


def test_in_a_window_the_labels_are_placed_after_its_paint(make_window, tmp_path, qtbot):
    path = tmp_path / "big.fsc"
    save_fsc(random_machine(random.Random(3), n_states=400), path)
    window = make_window(path)
    scene = window.scene
    qtbot.waitUntil(lambda: not scene._unplaced, timeout=20_000)
    at_once = DiagramScene(Document(random_machine(random.Random(3), n_states=400)))
    at_once.place_labels()
    assert {t: a.label_rect() for t, a in scene.transition_items.items()} == \
        {t: a.label_rect() for t, a in at_once.transition_items.items()}
