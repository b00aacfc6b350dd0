"""The panels docked in the real main window: scene clicks and panel clicks stay in step."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QSettings, Qt
from PySide6.QtTest import QTest

from fsc.designer.document import Document
from fsc.designer.mainwindow import MainWindow
from helpers.panels import click_index, find_row

EXAMPLES = Path(__file__).parents[2] / "examples"


@pytest.fixture
def window(qapp, qtbot, tmp_path):
    settings = QSettings(str(tmp_path / "settings.ini"), QSettings.Format.IniFormat)
    win = MainWindow(Document.open(EXAMPLES / "striker.fsc"), settings=settings,
                     recovery_dir=tmp_path / "recovery")
    qtbot.addWidget(win)
    win.resize(1400, 900)
    win.show()
    qtbot.waitExposed(win)
    return win


def click_state(qtbot, window, state_id: str) -> None:
    item = window.scene.state_items[state_id]
    centre = window.view.mapFromScene(item.sceneBoundingRect().center())
    QTest.mouseClick(window.view.viewport(), Qt.MouseButton.LeftButton,
                     Qt.KeyboardModifier.NoModifier, centre)


def test_scene_object_browser_and_properties_in_step(window, qtbot):
    objects = window.panels["object_browser"]
    properties = window.panels["property_browser"]
    click_state(qtbot, window, "KickState")
    assert window.document.selected_ids() == ["KickState"]
    assert [i.data() for i in objects.view.selectionModel().selectedRows(0)] == ["KickState"]
    assert properties.state_id.text() == "KickState"
    # and back: a click in the object browser selects the item in the scene
    click_index(qtbot, objects.view, find_row(objects.proxy, "CloseEnoughT \u2192 KickState"))
    assert window.scene.transition_items["CloseEnoughT"].isSelected()
    assert not window.scene.state_items["KickState"].isSelected()
    assert properties.transition_id.text() == "CloseEnoughT"
    # a rename in the property browser is redrawn in the scene and the tree
    properties.transition_id.setText("NearT")
    properties.transition_id.editingFinished.emit()
    assert "NearT" in window.scene.transition_items
    assert find_row(objects.proxy, "NearT \u2192 KickState") is not None
    window.document.undo_stack.undo()
    assert "CloseEnoughT" in window.scene.transition_items


def test_problem_click_selects_in_the_scene(window, qtbot):
    problems = window.panels["problems"]
    window.document.add_state(1200, 200, state_id="Lonely")
    qtbot.waitUntil(lambda: find_row(problems.model, "Lonely", column=1) is not None,
                    timeout=2000)
    click_index(qtbot, problems.view, find_row(problems.model, "Lonely", column=1))
    assert window.document.selected_ids() == ["Lonely"]
    assert window.scene.state_items["Lonely"].isSelected()
    assert window.panels["property_browser"].state_id.text() == "Lonely"
    window.document.undo_stack.undo()  # unmodified again: closing asks nothing
    assert not window.document.is_modified()
