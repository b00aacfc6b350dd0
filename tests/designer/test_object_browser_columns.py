"""The object browser's columns fit its panel: the element names as wide as they need, up to
part of the panel, the details beside them, nothing scrolled out of sight sideways."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication


def columns(browser):
    view = browser.view
    return view.columnWidth(0), view.columnWidth(1), view.viewport().width()


def test_both_columns_show_in_a_narrow_panel_and_names_get_room_when_wide(striker_window,
                                                                         tmp_path):
    window = striker_window
    browser = window.panels["object_browser"]
    dock = window.docks["object_browser"]
    window.resizeDocks([dock], [260], Qt.Orientation.Horizontal)
    QApplication.processEvents()
    element, details, room = columns(browser)
    assert element + details <= room + 1  # no sideways scrolling
    assert browser.view.horizontalScrollBar().maximum() == 0
    assert details >= room * 0.35  # the details are readable, not a sliver
    window.grab().save(str(tmp_path / "object_browser.png"))
    # a wide panel: the names are shown whole
    window.resizeDocks([dock], [700], Qt.Orientation.Horizontal)
    QApplication.processEvents()
    element, details, room = columns(browser)
    assert element == browser.view.sizeHintForColumn(0) and element + details <= room + 1
