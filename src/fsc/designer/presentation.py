"""How a design is drawn, beyond what it does: a colour per state, composites collapsed to a
box, notes on the canvas. Every change is an undo step on the document (view data, saved in
the file in FSC's namespace: docs/file-format.md).

Edit ▸ Add Note (Ctrl+Shift+N), View ▸ Collapse or Expand (Ctrl+Shift+C) and View ▸ Route
Arrows Around States (Ctrl+Shift+R; auto layout does it too) are window actions; the canvas's
context menus offer the same and a Colour submenu; the property browser has a Colour row.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, cast

from PySide6.QtGui import QColor, QIcon, QPixmap
from PySide6.QtWidgets import QMenu

from fsc.errors import ModelError

if TYPE_CHECKING:
    from fsc.designer.mainwindow import MainWindow
    from fsc.designer.property_browser import PropertyBrowser

PALETTE = (("Sky", "#cfe5fb"), ("Mint", "#cdebd3"), ("Sand", "#fbe7b5"),
           ("Peach", "#fbd3c0"), ("Rose", "#f6c6d6"), ("Lavender", "#ddd2f3"),
           ("Grey", "#dde1e6"), ("Slate", "#4f6478"))
"""The Colour submenu's choices (pale, so the text stays readable; one dark one)."""


def install(window: MainWindow) -> None:
    add = window._action("add_note", "Add &Note", lambda: add_note(window), "Ctrl+Shift+N",
                         "Put a note (a text box for readers) where you are looking")
    window.menus["edit"].insertAction(window.actions["select_all"], add)
    toggle = window._action(
        "collapse", "&Collapse or Expand", lambda: toggle_collapsed(window), "Ctrl+Shift+C",
        "Draw the selected composite states as closed boxes, or open them again")
    view = window.menus["view"]
    view.insertAction(window.actions["fit"], toggle)
    routes = window._action(
        "route_arrows", "&Route Arrows Around States", lambda: route_arrows(window),
        "Ctrl+Shift+R", "Draw the arrows that would cross a state around it (until an end "
        "moves); auto layout does it too")
    view.insertAction(window.actions["fit"], routes)


ROUTE_AFTER_LAYOUT = 1000
"""Auto layout routes the arrows itself up to this many (about 0.5 s of processor time);
with more it leaves that to View > Route Arrows Around States (auto layout of a huge
design must stay quick)."""


def route_after_layout(window: MainWindow) -> int:
    """Route the arrows after an auto layout, or say how to on a huge design."""
    if len(window.scene.transition_items) > ROUTE_AFTER_LAYOUT:
        window.show_message("Laid out; View \u25b8 Route Arrows Around States (Ctrl+Shift+R) "
                            "takes the arrows round the states")
        return 0
    return window.scene.route_arrows()


def route_arrows(window: MainWindow) -> int:
    """Route every arrow that crosses a state around the states; returns how many."""
    routed = window.scene.route_arrows()
    window.show_message(f"Routed {routed} arrow{'s' if routed != 1 else ''} around states"
                        if routed else "No arrow crosses a state")
    return routed


def add_note(window: MainWindow) -> str:
    """A new note in the middle of the view, its text editor open."""
    return window.scene.notes.add_at(window.centre_of_view())


def selected_composites(window: MainWindow) -> list[str]:
    doc = window.document
    return [i for i in doc.selected_ids()
            if doc.kind_of(i) == "state" and doc.machine.state(i).is_composite]


def toggle_collapsed(window: MainWindow, state_ids: list[str] | None = None) -> bool:
    """Collapse the given (default: selected) composites, or expand them when all are
    collapsed already; one undo step. False when none is a composite."""
    doc = window.document
    ids = selected_composites(window) if state_ids is None else state_ids
    if not ids:
        window.show_message("Select a composite state to collapse or expand")
        return False
    collapse = not all(doc.machine.state(i).collapsed for i in ids)
    doc.undo_stack.beginMacro("Collapse" if collapse else "Expand")
    try:
        for state_id in ids:
            doc.set_collapsed(state_id, collapse)
    finally:
        doc.undo_stack.endMacro()
    window.show_message(f"{'Collapsed' if collapse else 'Expanded'} {', '.join(ids)}")
    return True


def set_color(window: MainWindow, state_ids: list[str], color: str | None) -> None:
    try:
        window.document.set_state_color(state_ids, color)
    except ModelError as exc:
        window.show_message(str(exc))


def _browser(window: MainWindow) -> PropertyBrowser:
    return cast("PropertyBrowser", window.panels["property_browser"])


def swatch(color: str) -> QIcon:
    pixmap = QPixmap(14, 14)
    pixmap.fill(QColor(color))
    return QIcon(pixmap)


def color_menu(window: MainWindow, parent: QMenu, state_ids: list[str]) -> QMenu:
    """The Colour submenu for ``state_ids``: the palette, Other…, Default Colours."""
    menu = parent.addMenu("Co&lour")
    menu.setObjectName("colourMenu")
    for name, color in PALETTE:
        action = menu.addAction(swatch(color), name)
        action.triggered.connect(
            lambda checked=False, c=color: set_color(window, state_ids, c))
    menu.addSeparator()
    other = menu.addAction("&Other…")
    other.triggered.connect(lambda checked=False: _browser(window).choose_color(state_ids))
    reset = menu.addAction("&Default Colours")
    reset.setEnabled(any(window.document.machine.state(i).color for i in state_ids))
    reset.triggered.connect(lambda checked=False: set_color(window, state_ids, None))
    return menu
