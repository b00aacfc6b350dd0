"""States that reuse a design (SPEC section 8.3) in the designer: drawn as a composite whose
contents come from the file (read only: nothing of it is an item to select or drag);
double-click or Design > Open Included Design opens the file in its own window; saving it
there redraws every window that includes it."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import QSettings, Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QMessageBox

from fsc.designer.items import INCLUDE_SIZE, StateItem
from fsc.designer.mainwindow import MainWindow

BEHAVIOUR = Path(__file__).parents[1] / "data" / "behaviour"
SHOTS = Path(os.environ.get("FSC_SCREENSHOTS", "/tmp/fsc-screenshots"))


@pytest.fixture
def including(qtbot, tmp_path):
    for name in ("include_twice.fsc", "getup.fsc"):
        shutil.copy(BEHAVIOUR / name, tmp_path / name)
    settings = QSettings(str(tmp_path / "designer.ini"), QSettings.Format.IniFormat)
    window = MainWindow(settings=settings, recovery_dir=tmp_path / "recovery",
                        autosave_ms=3_600_000)
    window.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
    qtbot.addWidget(window)
    window.resize(1400, 880)
    window.show()
    qtbot.waitExposed(window)
    assert window.open_file(tmp_path / "include_twice.fsc")
    yield window
    for other in QApplication.topLevelWidgets():
        if isinstance(other, MainWindow) and other is not window:
            other.ask_save_changes = lambda: QMessageBox.StandardButton.Discard
            other.close()


def double_click_body(window, state_id: str) -> None:
    item = window.scene.state_items[state_id]
    at = item.mapToScene(item.box().center())
    view = window.view
    QTest.mouseDClick(view.viewport(), Qt.MouseButton.LeftButton,
                      Qt.KeyboardModifier.NoModifier, view.mapFromScene(at))


def other_windows(window) -> list[MainWindow]:
    return [w for w in QApplication.topLevelWidgets()
            if isinstance(w, MainWindow) and w is not window and w.isVisible()]


def test_an_include_draws_its_files_states_and_nothing_of_it_is_editable(including):
    scene = including.scene
    item = scene.state_items["Fall1"]
    preview = item._include
    assert preview is not None and preview.src == "getup.fsc" and not preview.error
    assert [b.id for b in preview.boxes] == ["Rise", "Settle"]
    assert [b.initial for b in preview.boxes] == [True, False]
    assert ("Rise", "Settle") in preview.arrows
    assert (item.box().width(), item.box().height()) == INCLUDE_SIZE
    assert "read only" in item.toolTip()
    # the sub-design's states are painted, not items: nothing to select, move or delete
    assert {i.element_id for i in scene.items() if isinstance(i, StateItem)} == \
        {"Fall1", "Fall2", "Play"}
    SHOTS.mkdir(parents=True, exist_ok=True)
    including.grab().save(str(SHOTS / "included-states.png"))


def test_double_click_opens_the_file_and_saving_it_redraws_the_includer(including, qtbot):
    double_click_body(including, "Fall1")
    opened = other_windows(including)
    assert len(opened) == 1
    sub = opened[0]
    assert sub.document.path.name == "getup.fsc"
    # the command finds the window that has it instead of opening a second one
    including.document.select(["Fall2"])
    assert including.open_included() is sub
    assert len(other_windows(including)) == 1
    # edit and save the sub-design there: both including states redraw from the file
    sub.document.add_state(500, 100)
    new = next(s.id for s in sub.document.machine.states if s.id not in ("Rise", "Settle"))
    assert sub.save()
    for state_id in ("Fall1", "Fall2"):
        shown = [b.id for b in including.scene.state_items[state_id]._include.boxes]
        assert shown == ["Rise", "Settle", new], state_id
    assert not including.document.is_modified()  # the includer's own file did not change
    SHOTS.mkdir(parents=True, exist_ok=True)
    sub.grab().save(str(SHOTS / "included-design-window.png"))


def test_a_missing_file_is_said_on_the_state(including, tmp_path):
    (tmp_path / "getup.fsc").unlink()
    including.document.includes.read.clear()
    including.scene._includes_changed()
    preview = including.scene.state_items["Fall1"]._include
    assert preview.error == "missing"
    assert "missing" in including.scene.state_items["Fall1"].toolTip()
    including.document.select(["Play"])
    assert including.open_included() is None  # not an include: nothing opens


def test_reusing_a_design_and_overriding_its_constant_in_the_property_browser(including,
                                                                               qtbot):
    doc = including.document
    browser = including.panels["property_browser"]
    including.docks["property_browser"].raise_()
    doc.select(["Play"])
    assert not browser.state_overrides.isVisible()
    browser.state_src.setFocus()
    qtbot.keyClicks(browser.state_src, "getup.fsc")
    qtbot.keyClick(browser.state_src, Qt.Key.Key_Return)
    assert doc.machine.state("Play").src == "getup.fsc"
    item = including.scene.state_items["Play"]
    assert (item.box().width(), item.box().height()) == INCLUDE_SIZE
    assert [b.id for b in item._include.boxes] == ["Rise", "Settle"]
    # the reused design's constant is listed with its own value; a value here overrides it
    table = browser.state_overrides
    assert table.isVisible() and table.item(0, 0).text() == "settle"
    assert table.item(0, 1).text() == "" and "1" in table.item(0, 1).toolTip()
    table.item(0, 1).setText("4")
    assert [(p.name, p.expr) for p in doc.machine.state("Play").overrides] == [("settle", "4")]
    table.item(0, 1).setText("four")  # not a literal: refused, nothing changes
    assert "literal" in browser.message.text()
    assert [(p.name, p.expr) for p in doc.machine.state("Play").overrides] == [("settle", "4")]
    doc.undo_stack.undo()
    assert doc.machine.state("Play").overrides == []
    doc.undo_stack.undo()
    assert doc.machine.state("Play").src is None
    assert including.scene.state_items["Play"]._include is None


def test_a_reused_design_changed_outside_the_designer_redraws(including, qtbot, tmp_path):
    text = (tmp_path / "getup.fsc").read_text("utf-8")
    (tmp_path / "getup.fsc").write_text(text.replace('id="Settle"', 'id="Steady"').replace(
        'target="Settle"', 'target="Steady"'), "utf-8")
    qtbot.waitUntil(lambda: [b.id for b in including.scene.state_items["Fall1"]._include.boxes]
                    == ["Rise", "Steady"], timeout=5_000)
