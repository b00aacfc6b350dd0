"""Moved states keep their cached pictures: the items' bounds are whole device pixels at the
view's zoom, so a move by a fraction of a pixel (and its undo) blits the pictures Qt has
instead of painting every box again."""

from __future__ import annotations

from fsc.designer import items
from fsc.io.fsc_format import save_fsc
from fsc.model import Machine, State, Transition

ZOOM = 0.2284667  # the zoom a 1,000-state design is fitted at: a move lands between pixels


def test_a_move_and_its_undo_paint_no_state_again(make_window, tmp_path, monkeypatch):
    states = [State(f"S{i}", (i % 8) * 173.3, (i // 8) * 97.7) for i in range(48)]
    for i, s in enumerate(states[:-1]):
        s.transitions.append(Transition(f"T{i}", f"S{i + 1}", "true"))
    path = tmp_path / "grid.fsc"
    save_fsc(Machine(name="Grid", states=states), path)
    painted: list[str] = []
    paint = items.StateItem.paint

    def counted(self, *args) -> None:
        painted.append(self.element_id)
        paint(self, *args)

    # (before the items exist: the binding looks a Python override up once per item)
    monkeypatch.setattr(items.StateItem, "paint", counted)
    window = make_window(path)
    window.view.set_zoom(ZOOM)
    window.view.centerOn(700.0, 300.0)
    scene, doc, viewport = window.scene, window.document, window.view.viewport()
    for item in scene.state_items.values():
        box = item.boundingRect()
        assert abs(box.width() * ZOOM - round(box.width() * ZOOM)) < 1e-6
        assert abs(box.height() * ZOOM - round(box.height() * ZOOM)) < 1e-6
    viewport.repaint()
    assert painted  # the states drawn into their pictures
    painted.clear()
    viewport.repaint()
    assert painted == []  # (the pictures are cached)
    doc.move_states({s.id: (s.x + 96.0, s.y + 56.0) for s in doc.machine.states})
    viewport.repaint()
    doc.undo_stack.undo()
    viewport.repaint()
    assert painted == []
    scene.state_items["S9"].update()  # (a state drawn afresh is seen painting)
    viewport.repaint()
    assert painted == ["S9"]
    assert scene.state_items["S9"].pos() == scene.state_rect("S9").topLeft()
    window.view.set_zoom(0.5)  # a new zoom: whole pixels at that one
    box = scene.state_items["S9"].boundingRect()
    assert abs(box.width() * 0.5 - round(box.width() * 0.5)) < 1e-6
