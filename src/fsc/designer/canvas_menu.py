"""Context menus on the canvas and the View menu's choice of arrow labels.

A right-click on a state, a transition or the empty canvas opens a menu of what can be done
there (as in Qt Creator's SCXML editor and yEd): rename, edit the condition or the actions,
make initial, raise or lower a priority, delete, lay out a composite's states, collapse or
expand a composite, colour states, open a reused design, add a state, a note or paste here,
make a composite of the selected states, edit or delete a note. Every entry is an edit
through the document (one undo step each) or a window command.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import QPoint, QPointF, QRectF
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QApplication, QMenu

from fsc.designer import presentation
from fsc.designer.document import CLIPBOARD_MIME
from fsc.designer.items import COMPOSITE_MARGIN, TITLE_H, snap
from fsc.errors import FscError, ModelError

if TYPE_CHECKING:
    from fsc.designer.mainwindow import MainWindow

ARRANGEMENTS = (("left", "Align &Left"), ("hcentre", "Align &Centres"),
                ("right", "Align &Right"), ("top", "Align &Top"),
                ("vcentre", "Align &Middles"), ("bottom", "Align &Bottom"),
                ("distribute_h", "Distribute &Horizontally"),
                ("distribute_v", "Distribute &Vertically"))
LABEL_MODES = (("id", "&Id and Priority"), ("condition", "&Condition"),
               ("both", "Id, Priority &and Condition"))


def install(window: MainWindow) -> None:
    """Context menus on the window's canvas; Arrow Labels in its View menu."""
    window.scene.contextMenuRequested.connect(
        lambda element, pos, screen: show_menu(window, element, pos, screen))
    zoom = QAction("Zoom to &Selection", window)
    zoom.setShortcut(QKeySequence("Ctrl+2"))
    zoom.setStatusTip("Show the selected states and transitions as large as they fit")
    zoom.triggered.connect(lambda checked=False: zoom_to_selection(window))
    window.actions["zoom_selection"] = zoom
    window.menus["view"].insertAction(window.actions["fit"], zoom)
    toggle = window.docks["overview"].toggleViewAction()  # for large designs: View > Overview
    toggle.setText("&Overview")
    window.actions["overview"] = toggle
    window.menus["view"].insertAction(window.actions["fit"], toggle)
    labels = window.menus["view"].addMenu("Arrow &Labels")
    labels.setObjectName("arrowLabelsMenu")
    group = QActionGroup(labels)
    for mode, text in LABEL_MODES:
        action = QAction(text, labels)
        action.setCheckable(True)
        action.setChecked(mode == window.scene.label_mode)
        action.triggered.connect(lambda checked=False, m=mode: window.scene.set_label_mode(m))
        group.addAction(action)
        labels.addAction(action)
        window.actions[f"labels_{mode}"] = action


def zoom_to_selection(window: MainWindow) -> bool:
    """Zoom the canvas to the selected elements; False when nothing is selected."""
    scene = window.scene
    rect = QRectF()
    for element_id in window.document.selected_ids():
        item = scene.state_items.get(element_id) or scene.transition_items.get(element_id)
        if item is not None:
            rect = rect.united(item.sceneBoundingRect())
    if rect.isEmpty():
        window.show_message("Select states or transitions to zoom to")
        return False
    window.view.zoom_to(rect)
    return True


def show_menu(window: MainWindow, element_id: str, pos: QPointF, screen: QPoint) -> QMenu:
    menu = build_menu(window, element_id, pos)
    menu.popup(screen)
    return menu


def build_menu(window: MainWindow, element_id: str, pos: QPointF) -> QMenu:
    """The menu for ``element_id`` (a state, a transition, or "" for the canvas at ``pos``)."""
    menu = QMenu(window)
    menu.setObjectName("canvasMenu")
    kind = window.document.kind_of(element_id) if element_id else None

    def add(text: str, slot, enabled: bool = True) -> QAction:
        action = menu.addAction(text)
        action.setEnabled(enabled)
        action.triggered.connect(lambda checked=False: _run(window, slot))
        return action

    if kind == "state":
        _state_entries(window, element_id, pos, add, menu)
    elif kind == "transition":
        _transition_entries(window, element_id, add, menu)
    elif kind == "note":
        add("&Edit Note", lambda: window.scene.notes.start_edit(element_id))
        menu.addSeparator()
        add("&Delete", window.delete_selection)
    else:
        add("Add &State Here", lambda: window.scene.add_state_at(pos))
        add("Add &Note Here", lambda: window.scene.notes.add_at(pos))
        add("&Paste Here", lambda: paste_at(window, pos), _has_fragment())
        menu.addSeparator()
        menu.addAction(window.actions["select_all"])
        menu.addAction(window.actions["fit"])
        if "auto_layout" in window.actions:
            menu.addAction(window.actions["auto_layout"])
    return menu


def _state_entries(window: MainWindow, state_id: str, pos: QPointF, add, menu: QMenu) -> None:
    doc = window.document
    state = doc.machine.state(state_id)
    add("Re&name", window.rename_selection)
    add("Edit &Actions…", lambda: window.edit_actions(state_id))
    add("Set as &Initial State", lambda: doc.set_initial(state_id),
        not window.scene.is_initial(state_id))
    if state.is_composite and not state.collapsed:
        add("Add State &Inside", lambda: window.scene.add_state_at(pos))
        add("&Lay Out Its States", lambda: _lay_out(window, [state_id]))
    composites = presentation.selected_composites(window) or (
        [state_id] if state.is_composite else [])
    if composites:
        closed = all(doc.machine.state(i).collapsed for i in composites)
        add("E&xpand" if closed else "&Collapse",
            lambda: presentation.toggle_collapsed(window, composites))
    if state.src is not None:
        add("&Open Reused Design", lambda: window.open_included(state_id))
    siblings = _selected_siblings(window)
    add("&Make Composite from Selection", lambda: make_composite(window, siblings),
        bool(siblings))
    selected = [i for i in doc.selected_ids() if doc.kind_of(i) == "state"]
    if len(selected) >= 2:
        arrange = menu.addMenu("A&lign and Distribute")
        for key, text in ARRANGEMENTS:
            action = arrange.addAction(text)
            action.setEnabled(len(selected) >= (3 if key.startswith("distribute") else 2))
            action.triggered.connect(
                lambda checked=False, k=key: _run(window, lambda: arrange_states(window, k)))
    presentation.color_menu(window, menu, selected or [state_id])
    menu.addSeparator()
    add("&Delete", window.delete_selection)


def _transition_entries(window: MainWindow, transition_id: str, add, menu: QMenu) -> None:
    doc = window.document
    source, transition = doc.machine.transition(transition_id)
    index = source.transitions.index(transition)
    add("Re&name", window.rename_selection)
    add("Edit &Condition…", lambda: window.edit_condition(transition_id))
    add("&Raise Priority", lambda: doc.move_transition(transition_id, index - 1), index > 0)
    add("&Lower Priority", lambda: doc.move_transition(transition_id, index + 1),
        index < len(source.transitions) - 1)
    menu.addSeparator()
    add("&Delete", window.delete_selection)


def _run(window: MainWindow, slot) -> None:
    try:
        slot()
    except (ModelError, FscError) as exc:
        window.show_message(str(exc))


def _lay_out(window: MainWindow, ids: list[str]) -> None:
    from fsc.designer.auto_layout import lay_out

    if lay_out(window.document, window, ids, message=window.show_message, scene=window.scene):
        presentation.route_after_layout(window)


def _has_fragment() -> bool:
    mime = QApplication.clipboard().mimeData()
    return mime is not None and mime.hasFormat(CLIPBOARD_MIME)


def paste_at(window: MainWindow, pos: QPointF) -> list[str]:
    """Paste the copied states and notes centred on ``pos`` (the states inside the
    composite there, if any): one undo step."""
    from fsc.io.fsc_format import read_fsc_bytes

    mime = QApplication.clipboard().mimeData()
    if mime is None or not mime.hasFormat(CLIPBOARD_MIME):
        window.show_message("Nothing to paste")
        return []
    data = bytes(mime.data(CLIPBOARD_MIME).data())
    fragment = read_fsc_bytes(data).machine
    tops = [(s.x, s.y) for s in fragment.states] + [(n.x, n.y) for n in fragment.notes]
    if not tops:
        return []
    cx = sum(x for x, _ in tops) / len(tops)
    cy = sum(y for _, y in tops) / len(tops)
    under = window.scene.state_item_at(pos)
    parent = under.element_id if under is not None and window.document.machine.state(
        under.element_id).is_composite else None
    ids = window.document.paste_fragment(data, (snap(pos.x() - cx), snap(pos.y() - cy)),
                                         parent_id=parent)
    window.document.select(ids)
    window.show_message(f"Pasted {', '.join(ids)}")
    return ids


def _selected_siblings(window: MainWindow) -> list[str]:
    """The selected states when they share one container (else none)."""
    doc = window.document
    states = [i for i in doc.selected_ids() if doc.kind_of(i) == "state"]
    parents = {(p.id if (p := doc.machine.parent_of(i)) else None) for i in states}
    return states if states and len(parents) == 1 else []


def make_composite(window: MainWindow, ids: list[str]) -> str | None:
    """Put sibling states into a new composite state drawn around them, as one undo step;
    the initial states stay what they were (the new composite takes the place of an initial
    state it swallows)."""
    doc, scene = window.document, window.scene
    if not ids:
        return None
    parent = doc.machine.parent_of(ids[0])
    parent_id = parent.id if parent else None
    initial = next((i for i in ids if scene.is_initial(i)), None)
    area = QRectF()
    for state_id in ids:
        area = area.united(scene.state_rect(state_id))
    area = area.adjusted(-COMPOSITE_MARGIN, -COMPOSITE_MARGIN - TITLE_H, COMPOSITE_MARGIN,
                         COMPOSITE_MARGIN)
    stack = doc.undo_stack
    stack.beginMacro("Make composite")
    try:
        new_id = doc.add_state(area.center().x(), area.center().y(), parent_id,
                               doc.machine.unique_id("Composite"))
        for state_id in ids:
            doc.reparent_state(state_id, new_id)
        doc.resize_state(new_id, snap(area.width() + 10), snap(area.height() + 10))
        if initial is not None:
            doc.set_initial(new_id)
            doc.set_initial(initial)
    finally:
        stack.endMacro()
    doc.select([new_id])
    window.show_message(f"Made {new_id} around {', '.join(ids)} (F2 renames it)")
    return new_id


def arrange_states(window: MainWindow, how: str) -> bool:
    """Align the selected states' boxes (left, hcentre, right, top, vcentre, bottom) or
    spread them evenly (distribute_h, distribute_v), as one undo step."""
    doc, scene = window.document, window.scene
    ids = [i for i in doc.selected_ids() if doc.kind_of(i) == "state"]
    chosen = set(ids)
    # a state inside another selected one moves with it
    ids = [i for i in ids if not any(a.id in chosen for a in doc.machine.ancestors(i)[:-1])]
    if len(ids) < 2:
        return False
    rects = {i: scene.state_rect(i) for i in ids}
    moves: dict[str, tuple[float, float]] = {}
    if how.startswith("distribute"):
        horizontal = how == "distribute_h"
        order = sorted(ids, key=lambda i: rects[i].center().x() if horizontal
                       else rects[i].center().y())
        first = rects[order[0]].center()
        last = rects[order[-1]].center()
        for k, state_id in enumerate(order):
            t = k / (len(order) - 1)
            c = rects[state_id].center()
            moves[state_id] = ((first.x() + (last.x() - first.x()) * t, c.y()) if horizontal
                               else (c.x(), first.y() + (last.y() - first.y()) * t))
    else:
        edge = {"left": min(r.left() for r in rects.values()),
                "right": max(r.right() for r in rects.values()),
                "top": min(r.top() for r in rects.values()),
                "bottom": max(r.bottom() for r in rects.values()),
                "hcentre": sum(r.center().x() for r in rects.values()) / len(rects),
                "vcentre": sum(r.center().y() for r in rects.values()) / len(rects)}[how]
        for state_id, r in rects.items():
            c = r.center()
            x = {"left": edge + r.width() / 2, "right": edge - r.width() / 2,
                 "hcentre": edge}.get(how, c.x())
            y = {"top": edge + r.height() / 2, "bottom": edge - r.height() / 2,
                 "vcentre": edge}.get(how, c.y())
            moves[state_id] = (x, y)
    # the model keeps each state's centre; a composite drawn to fit may differ from its box
    positions = {}
    for state_id, (x, y) in moves.items():
        state = doc.machine.state(state_id)
        c = rects[state_id].center()
        positions[state_id] = (state.x + x - c.x(), state.y + y - c.y())
    doc.move_states(positions)
    return True
