"""The main window around the canvas: menus and shortcuts, panels docked and in step with the
scene, Check, export, and keys typed into editors not stolen by the window's shortcuts."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QImage, QKeySequence
from PySide6.QtTest import QTest

from helpers.designer_ui import click, double_click, state_centre


def menu_texts(window) -> dict[str, list[str]]:
    menus = {}
    for action in window.menuBar().actions():
        items = [a.text().replace("&", "") for a in action.menu().actions() if a.text()]
        menus[action.text().replace("&", "")] = items
    return menus


def test_menus_hold_every_command_with_standard_shortcuts(window):
    menus = menu_texts(window)
    assert menus["File"] == ["New", "Open…", "Open Recent", "Save", "Save As…",
                             "Export Image…", "Print…", "Quit"]
    assert menus["Edit"][:2] == ["Undo", "Redo"]
    assert menus["Edit"][2:] == ["Cut", "Copy", "Paste", "Delete", "Rename", "Add Note",
                                 "Select All", "Find…"]
    assert menus["View"] == ["Zoom In", "Zoom Out", "Actual Size", "Zoom to Selection",
                             "Overview", "Collapse or Expand", "Route Arrows Around States",
                             "Fit to Window", "Panels", "Arrow Labels"]
    assert menus["Design"] == ["Check", "Generate", "Build", "Run", "Step", "Pause",
                               "Reset Run", "Toggle Breakpoint", "Save Run as Test…",
                               "Run Tests", "Compare With…", "Auto Layout",
                               "Open Included Design"]
    assert window.menus["design"].title() == "&Design"  # kept by id, not found by its label
    standard = QKeySequence.StandardKey
    for key, seq in [("new", standard.New), ("open", standard.Open), ("save", standard.Save),
                     ("undo", standard.Undo), ("redo", standard.Redo), ("copy", standard.Copy),
                     ("paste", standard.Paste), ("find", standard.Find),
                     ("print", standard.Print)]:
        assert window.actions[key].shortcut() == QKeySequence(seq), key
    # the Design actions work from the start, each saying what it does
    for key, shortcut in [("generate", "Ctrl+G"), ("build", "Ctrl+B"), ("run", "F5"),
                          ("step", "F10"), ("pause", "F6"), ("breakpoint", "F9")]:
        action = window.actions[key]
        assert action.isEnabled() and action.shortcut() == QKeySequence(shortcut), key
        assert action.statusTip() and "not available" not in action.statusTip()


def test_panels_are_docked_and_follow_the_scene_selection(striker_window):
    w = striker_window
    assert {"toolbox", "object_browser", "property_browser", "problems"} <= set(w.docks)
    click(w, *state_centre(w, "KickState"))
    assert w.document.selected_ids() == ["KickState"]
    props = w.panels["property_browser"]
    assert props.element_id == "KickState"
    browser = w.panels["object_browser"]
    chosen = {browser.proxy.mapToSource(i).data() for i in
              browser.view.selectionModel().selectedRows()}
    assert chosen == {"KickState"}
    # and the other way: the document selection (from any panel) selects in the scene
    w.document.select(["BallKnownT"])
    assert w.scene.transition_items["BallKnownT"].isSelected()
    assert not w.scene.state_items["KickState"].isSelected()
    # each panel can be hidden and shown from View > Panels
    toggle = w.docks["problems"].toggleViewAction()
    toggle.trigger()
    assert w.docks["problems"].isHidden()


def test_check_lists_problems_and_a_click_selects_the_element(striker_window, qtbot):
    w = striker_window
    w.document.add_state(1200, 900, state_id="Lonely")  # unreachable: a warning
    w.actions["check"].trigger()
    panel = w.panels["problems"]
    qtbot.waitUntil(lambda: any(d.element == "Lonely" for d in panel.diagnostics()))
    assert "1 warnings" in w.problems_label.text() or "warning" in w.problems_label.text()
    diagnostic = next(d for d in panel.diagnostics() if d.element == "Lonely")
    panel.diagnosticActivated.emit(diagnostic)
    assert w.document.selected_ids() == ["Lonely"]
    visible = w.view.mapToScene(w.view.viewport().rect()).boundingRect()
    assert visible.intersects(w.scene.state_rect("Lonely"))


def test_export_image_png_and_svg(striker_window, tmp_path):
    w = striker_window
    w.document.select(["KickState"])
    png, svg = tmp_path / "d.png", tmp_path / "d.svg"
    assert w.export_image(png) and w.export_image(svg)
    image = QImage(str(png))
    rect = w.scene.items_rect()
    assert image.width() >= rect.width() and image.height() >= rect.height()
    text = svg.read_text()
    assert "<svg" in text and "KickState" in text
    assert w.document.selected_ids() == ["KickState"]  # exported without the highlight


def test_typing_in_the_inline_editor_is_not_taken_by_window_shortcuts(striker_window):
    w = striker_window
    doc = w.document
    item = w.scene.state_items["KickState"]
    p = item.mapRectToScene(item.title_rect()).center()
    double_click(w, p.x(), p.y())
    viewport = w.view.viewport()
    QTest.keyClick(viewport, Qt.Key.Key_End)
    QTest.keyClick(viewport, Qt.Key.Key_Delete)  # the text's Delete, not Edit > Delete
    QTest.keyClick(viewport, Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
    QTest.keyClicks(viewport, "Shoot")
    QTest.keyClick(viewport, Qt.Key.Key_Return)
    assert doc.kind_of("Shoot") == "state"
    assert len(doc.machine.states) == 3
    # the find box keeps its keys too
    w.find_edit.setFocus()
    QTest.keyClicks(w.find_edit, "Kick")
    QTest.keyClick(w.find_edit, Qt.Key.Key_Backspace)
    QTest.keyClick(w.find_edit, Qt.Key.Key_Delete)
    assert len(doc.machine.states) == 3 and w.find_edit.text() == "Kic"


def test_new_replaces_the_document_and_undo_follows_it(striker_window):
    w = striker_window
    w.document.rename("KickState", "K")
    assert w.new_file()  # the fixture answers Discard
    assert w.document.machine.states == [] and w.scene.state_items == {}
    assert w.windowTitle() == "untitled.fsc[*] — FSC Designer"
    assert not w.actions["undo"].isEnabled()
    w.document.add_state(0, 0)
    assert w.actions["undo"].isEnabled()
    w.actions["undo"].trigger()
    assert w.document.machine.states == []


def test_opening_a_broken_file_says_why_and_keeps_the_current_design(striker_window, tmp_path):
    w = striker_window
    bad = tmp_path / "broken.fsc"
    bad.write_text("<scxml><state id=")
    assert not w.open_file(bad)
    assert w.errors and "broken.fsc" in w.errors[-1]
    assert w.document.kind_of("KickState") == "state"


def test_clicking_the_state_tool_adds_a_state_in_view(window):
    window.toolbox.state_button.click()
    assert [s.id for s in window.document.machine.states] == ["State"]
    centre = window.centre_of_view()
    s = window.document.machine.states[0]
    assert abs(s.x - centre.x()) <= 10 and abs(s.y - centre.y()) <= 10


def test_middle_button_pans_the_canvas(striker_window):
    w = striker_window
    viewport = w.view.viewport()
    before = w.centre_of_view()
    QTest.mousePress(viewport, Qt.MouseButton.MiddleButton, Qt.KeyboardModifier.NoModifier,
                     viewport.rect().center())
    QTest.mouseMove(viewport, viewport.rect().center() + QPoint(-120, -80))
    QTest.mouseRelease(viewport, Qt.MouseButton.MiddleButton, Qt.KeyboardModifier.NoModifier,
                       viewport.rect().center() + QPoint(-120, -80))
    after = w.centre_of_view()
    assert (after.x() - before.x(), after.y() - before.y()) == (120, 80)
    assert w.document.undo_stack.count() == 0  # nothing in the design moved


def test_redo_has_every_platform_binding_and_a_vanished_recent_file_is_dropped(
        make_window, tmp_path):
    w = make_window()
    assert len(w.actions["redo"].shortcuts()) >= 1
    assert w.actions["redo"].shortcuts() == QKeySequence.keyBindings(
        QKeySequence.StandardKey.Redo)
    gone = tmp_path / "gone.fsc"
    gone.write_bytes((Path(__file__).parent / "data" / "built_by_hand.fsc").read_bytes())
    assert w.open_file(gone)
    gone.unlink()
    assert not w.open_file(gone)
    assert w.settings.recent_files() == []
