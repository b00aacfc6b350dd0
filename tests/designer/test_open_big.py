"""Opening a big design in the window: the canvas and the overview paint it once it is drawn
whole and fitted (never the half-drawn scene while the progress steps let events through),
and nothing checks it while it is being drawn; a cancelled open paints the old design again."""

from __future__ import annotations

import gc
import random

import pytest
from PySide6.QtCore import QEvent, QObject
from tests.helpers.machines import random_machine

import fsc.analysis
import fsc.designer.progress as progress
from fsc.io.fsc_format import save_fsc


class PaintCounter(QObject):
    """Counts the paint events of the widgets it watches while ``counting`` is set."""

    def __init__(self) -> None:
        super().__init__()
        self.counting = False
        self.paints = 0

    def eventFilter(self, watched, event) -> bool:
        if self.counting and event.type() == QEvent.Type.Paint:
            self.paints += 1
        return False


@pytest.fixture
def big_file(tmp_path):
    path = tmp_path / "big.fsc"
    save_fsc(random_machine(random.Random(1), n_states=600), path)
    return path


def watch_building(window, monkeypatch):
    """A paint counter over the canvas and the overview, counting while the scene builds;
    and the checker's runs: (during the build?, the machine checked)."""
    counter = PaintCounter()
    window.docks["overview"].show()  # a second view of the same scene
    for view in window.scene.views():
        view.viewport().installEventFilter(counter)
    checks: list[tuple[bool, object]] = []
    real_check = fsc.analysis.check

    def check(machine, *args, **kwargs):
        checks.append((counter.counting, machine))
        return real_check(machine, *args, **kwargs)

    monkeypatch.setattr(fsc.analysis, "check", check)
    # every step shows the dialog and lets events through (a huge design's open, made short)
    monkeypatch.setattr(progress, "SHOW_AFTER_S", 0.0)
    monkeypatch.setattr(progress, "EVENTS_EVERY_S", 0.0)
    real_set_document = window.scene.set_document

    def set_document(document, report=None, **kwargs):
        counter.counting = report is not None  # the build of the opened design
        try:
            real_set_document(document, report, **kwargs)
        finally:
            counter.counting = False

    monkeypatch.setattr(window.scene, "set_document", set_document)
    return counter, checks


def test_no_view_paints_a_big_design_before_it_is_drawn_whole(window, big_file, monkeypatch):
    counter, checks = watch_building(window, monkeypatch)
    window.document.add_state(0, 0, state_id="Mine")  # the canvas's marks are due soon
    collecting = gc.isenabled()
    assert window.open_file(big_file)
    assert counter.paints == 0
    assert gc.isenabled() == collecting  # (paused while the items were made)
    # nothing checked the design while it was being drawn
    assert (True, window.document.machine) not in checks
    # then the window shows it: the canvas and the overview paint the whole design
    counter.counting = True
    window.view.viewport().repaint()
    window.docks["overview"].widget().viewport().repaint()
    assert counter.paints == 2
    visible = window.view.mapToScene(window.view.viewport().rect()).boundingRect()
    assert visible.contains(window.scene.items_rect())


def test_a_cancelled_open_paints_the_design_the_window_had(window, big_file, monkeypatch,
                                                           qtbot):
    from PySide6.QtCore import QTimer
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QProgressDialog, QPushButton

    from helpers.designer_ui import LEFT

    counter, _ = watch_building(window, monkeypatch)
    window.document.add_state(0, 0, state_id="Mine")
    window.document.undo_stack.setClean()

    def press_cancel():
        dialog = window.findChild(QProgressDialog, "progressDialog")
        QTest.mouseClick(dialog.findChild(QPushButton), LEFT)

    QTimer.singleShot(0, press_cancel)
    collecting = gc.isenabled()
    assert not window.open_file(big_file)
    assert counter.paints == 0
    assert gc.isenabled() == collecting
    assert set(window.scene.state_items) == {"Mine"}
    counter.counting = True
    window.view.viewport().repaint()
    assert counter.paints >= 1
    image = window.view.viewport().grab().toImage()
    centre = window.view.mapFromScene(window.scene.state_rect("Mine").center())
    assert image.pixelColor(centre).name() != "#ffffff"  # the state is painted again


def test_the_items_are_drawn_at_the_zoom_the_fit_chooses_once(window, big_file, monkeypatch):
    from PySide6.QtCore import Qt

    scene, view = window.scene, window.view
    chosen = []
    real_apply_cache = scene._apply_cache

    def apply_cache():
        chosen.append(view.zoom())
        real_apply_cache()

    monkeypatch.setattr(scene, "_apply_cache", apply_cache)
    assert window.open_file(big_file)
    zoom = view.zoom()
    assert zoom < 1.0 and chosen == [zoom]  # the pictures chosen once, at the zoom shown
    items = [*scene.state_items.values(), *scene.transition_items.values()]
    for item in items:  # bounds of whole pixels at that zoom (a move blits the pictures)
        for side in (item.boundingRect().width(), item.boundingRect().height()):
            assert abs(side * zoom - round(side * zoom)) < 1e-6
    # the box a fit measures is the same at any zoom: a fit again changes nothing
    box = scene.items_rect()
    view.fit()
    assert view.zoom() == zoom and chosen == [zoom]
    view.zoom_in()
    assert scene.items_rect() == box and len(chosen) == 2
    view.fit()
    assert view.zoom() == zoom
    visible = view.mapToScene(view.viewport().rect()).boundingRect()
    assert visible.contains(box)
    # the fit's zoom is Qt's own fitInView's
    view.fitInView(box.adjusted(-40, -40, 40, 40), Qt.AspectRatioMode.KeepAspectRatio)
    assert abs(view.zoom() - zoom) < 1e-9 * zoom


def test_the_labels_places_are_searched_after_the_first_paint(window, big_file, monkeypatch,
                                                              qtbot):
    from fsc.designer.scene import DiagramScene

    # every progress step lets events through, and a search slice would be due at once
    monkeypatch.setattr(progress, "SHOW_AFTER_S", 0.0)
    monkeypatch.setattr(progress, "EVENTS_EVERY_S", 0.0)
    monkeypatch.setattr(DiagramScene, "LABELS_DELAY_MS", 0)
    assert window.open_file(big_file)
    scene = window.scene
    # drawn and painted with every label at its home spot: none was searched for yet
    assert set(scene._unplaced) == set(scene.transition_items)
    qtbot.waitUntil(lambda: not scene._unplaced, timeout=20_000)  # the event loop's slices


def test_the_object_browser_of_a_big_design_has_every_row_read_only_with_its_tooltip(
        window, big_file, qtbot):
    from fsc.designer.object_browser import ID_ROLE, KIND_ROLE

    assert window.open_file(big_file)
    browser = window.panels["object_browser"]
    model = browser.model
    qtbot.waitUntil(lambda: model.rowCount() == 1, timeout=20_000)  # filled after the paint
    machine = window.document.machine
    rows: dict[str, int] = {}

    def visit(item) -> None:
        for row in range(item.rowCount()):
            element, detail = item.child(row, 0), item.child(row, 1)
            for cell in (element, detail):
                assert not cell.isEditable() and cell.isSelectable() and cell.isEnabled()
                assert cell.toolTip()
            rows[element.data(KIND_ROLE)] = rows.get(element.data(KIND_ROLE), 0) + 1
            visit(element)

    visit(model.invisibleRootItem())
    states = list(machine.all_states())
    assert rows == {"machine": 1, "state": len(states),
                    "transition": sum(len(s.transitions) for s in states),
                    "action": sum(len(s.actions) for s in states)}
    top = model.item(0, 0)
    assert top.data(KIND_ROLE) == "machine" and top.child(0, 0).data(ID_ROLE) == \
        machine.states[0].id
    assert browser.view.isExpanded(browser.proxy.mapFromSource(top.child(0, 0).index())) or \
        not top.child(0, 0).hasChildren()


def test_the_design_shown_before_is_not_worked_on_once_another_is_opened(
        window, big_file, tmp_path, monkeypatch, qtbot):
    from fsc.analysis import PENDING
    from fsc.designer.document import Document

    # slices short enough that a fast machine does not prove the whole design in the first,
    # and none of its states proved by an earlier test (the proofs are kept by guard texts)
    monkeypatch.setattr(Document, "PROOF_SLICE_S", 0.002)
    fsc.analysis.clear_caches()
    assert window.open_file(big_file)
    first = window.document
    assert any(d.code == PENDING for d in first.diagnostics())  # its proof goes on in slices
    other = tmp_path / "other.fsc"
    save_fsc(random_machine(random.Random(2), n_states=600), other)
    counter, _ = watch_building(window, monkeypatch)  # (the events go through at every step)
    proved: list[object] = []
    real_analyse = fsc.analysis.analyse_design

    def analyse_design(machine, *args, **kwargs):
        proved.append(machine)
        return real_analyse(machine, *args, **kwargs)

    monkeypatch.setattr(fsc.analysis, "analyse_design", analyse_design)
    scene = window.scene
    labels_searched_while_drawing: list[bool] = []
    real_place = scene.place_labels

    def place_labels(*args, **kwargs):
        labels_searched_while_drawing.append(counter.counting)
        return real_place(*args, **kwargs)

    monkeypatch.setattr(scene, "place_labels", place_labels)
    assert scene._unplaced  # the first design's labels are still being placed
    assert window.open_file(other)
    # the design opened is proved; the one it replaced neither while the new one was being
    # drawn (it was still shown) nor after: its slices took the event loop's time
    qtbot.waitUntil(lambda: window.document.machine in proved, timeout=20_000)
    qtbot.wait(300)
    assert first.machine not in proved
    # nor were labels placed while the new design was half drawn
    assert True not in labels_searched_while_drawing
