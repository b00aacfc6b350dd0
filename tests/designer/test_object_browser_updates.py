"""After an edit, the object browser shows exactly what a browser made afresh from the edited
design shows (rows, labels, tooltips, fonts, flags, expansion, selection), while the rows the
edit did not touch stay the same rows."""

from __future__ import annotations

import random

import pytest
from PySide6.QtCore import QModelIndex, Qt
from PySide6.QtTest import QTest

from fsc.designer.document import Document
from fsc.designer.object_browser import ID_ROLE, KIND_ROLE, ObjectBrowser
from fsc.designer.progress import FILL_LATER_ABOVE
from helpers.machines import random_machine
from helpers.panels import click_index


def make_browser(qtbot, doc: Document) -> ObjectBrowser:
    browser = ObjectBrowser(doc)
    qtbot.addWidget(browser)
    browser.resize(420, 700)
    browser.show()
    browser.refresh()  # (a big design's first fill waits for a timer)
    return browser


def picture(browser: ObjectBrowser) -> list:
    """Everything the tree shows, row by row, depth first, through the filter."""
    proxy, view = browser.proxy, browser.view
    selection = view.selectionModel()
    rows: list = []

    def visit(parent: QModelIndex, depth: int) -> None:
        for row in range(proxy.rowCount(parent)):
            cells = [proxy.index(row, column, parent) for column in range(2)]
            element = cells[0]
            rows.append((depth, element.data(), cells[1].data(), element.data(ID_ROLE),
                         element.data(KIND_ROLE),
                         [c.data(Qt.ItemDataRole.ToolTipRole) for c in cells],
                         [int(proxy.flags(c).value) for c in cells],
                         bool(element.data(Qt.ItemDataRole.FontRole) is not None
                              and element.data(Qt.ItemDataRole.FontRole).bold()),
                         view.isExpanded(element) if proxy.hasChildren(element) else None,
                         selection.isRowSelected(row, parent)))
            visit(element, depth + 1)

    visit(QModelIndex(), 0)
    return rows


def fresh_picture(qtbot, doc: Document, browser: ObjectBrowser) -> list:
    """What a new browser of the same design shows, with the same rows collapsed and the same
    filter typed."""
    other = make_browser(qtbot, doc)
    for element in browser._collapsed:
        item = other._items.get(element)
        if item is not None:
            other.view.collapse(other.proxy.mapFromSource(item.index()))
    if browser.filter_edit.text():
        QTest.keyClicks(other.filter_edit, browser.filter_edit.text())
    shown = picture(other)
    other.set_document(None)
    other.deleteLater()
    return shown


@pytest.fixture
def big(qapp):
    doc = Document(random_machine(random.Random(1), n_states=1000))
    assert sum(1 for _ in doc.machine.all_states()) > FILL_LATER_ABOVE
    return doc


def test_a_drop_into_a_composite_of_a_big_design_shows_at_once_and_keeps_the_other_rows(
        big, qtbot):
    doc, machine = big, big.machine
    browser = make_browser(qtbot, doc)
    composite = next(s for s in machine.states if s.is_composite and s.children)
    leaves = [s for s in machine.states if not s.is_composite][:5]
    kept = [s for s in machine.states if s is not composite and s not in leaves][-1]
    kept_row = browser._items[kept.id]
    # the user collapsed a composite (its row clicked, then the Left key) and selected a
    # state to move by clicking its row
    composite_row = browser.proxy.mapFromSource(browser._items[composite.id].index())
    click_index(qtbot, browser.view, composite_row)
    QTest.keyClick(browser.view, Qt.Key.Key_Left)
    assert not browser.view.isExpanded(composite_row)
    click_index(qtbot, browser.view, browser.proxy.mapFromSource(
        browser._items[leaves[0].id].index()))
    assert doc.selected_ids() == [leaves[0].id]

    doc.move_states({s.id: (composite.x, composite.y) for s in leaves},
                    parents=dict.fromkeys((s.id for s in leaves), composite.id))
    # shown without waiting for a timer; the other rows are the same rows
    moved = browser._items[leaves[0].id]
    assert moved.parent() is browser._items[composite.id]
    assert browser._items[kept.id] is kept_row
    assert picture(browser) == fresh_picture(qtbot, doc, browser)
    assert browser.selected_elements() == [leaves[0].id]

    doc.undo_stack.undo()
    assert browser._items[leaves[0].id].parent() is browser.model.item(0)
    assert browser._items[kept.id] is kept_row
    assert picture(browser) == fresh_picture(qtbot, doc, browser)


def test_renames_conditions_and_deletes_on_a_big_design_match_a_fresh_browser(big, qtbot):
    doc, machine = big, big.machine
    browser = make_browser(qtbot, doc)
    leaf = next(s for s in machine.all_states() if not s.children and s.transitions)
    into = [t for s in machine.all_states() for t in s.transitions if t.target == leaf.id]
    doc.rename(leaf.id, "Renamed")
    for t in into:  # the rows of the transitions into it show the new name
        assert browser._items[t.id].text() == f"{t.id} \u2192 Renamed"
    doc.set_condition(into[0].id if into else leaf.transitions[0].id, "robot.x > 3")
    doc.set_initial(leaf.id if machine.parent_of("Renamed") is None else "Renamed")
    doc.remove_elements([next(s.id for s in machine.states if s.is_composite)])
    doc.select(["Renamed", leaf.transitions[0].id])
    assert picture(browser) == fresh_picture(qtbot, doc, browser)


def test_deleting_many_states_of_a_big_design_and_undoing_it_match_a_fresh_browser(big, qtbot):
    doc, machine = big, big.machine
    browser = make_browser(qtbot, doc)
    composite = next(s for s in machine.states if s.is_composite and s.children)
    browser.view.collapse(browser.proxy.mapFromSource(browser._items[composite.id].index()))
    doomed = [s.id for s in machine.states if s is not composite][::2]
    doc.remove_elements(doomed)  # more rows than one update moves: the tree is filled anew
    assert not set(doomed) & set(browser._items)
    assert picture(browser) == fresh_picture(qtbot, doc, browser)
    doc.undo_stack.undo()
    doc.select(doomed[:3])
    assert picture(browser) == fresh_picture(qtbot, doc, browser)
    assert not browser.view.isExpanded(
        browser.proxy.mapFromSource(browser._items[composite.id].index()))
    assert browser.selected_elements() == doomed[:3]


EDITS = ("add state", "add child", "delete", "rename", "condition", "add transition",
         "priority", "add action", "remove action", "move action", "drop", "to top",
         "initial", "note", "note text", "machine name", "undo", "redo", "select", "platform")


def random_edit(rng: random.Random, doc: Document, n: int) -> None:
    machine = doc.machine
    states = list(machine.all_states())
    composites = [s for s in states if s.children]
    transitions = [t for s in states for t in s.transitions]
    kind = rng.choice(EDITS)
    state = rng.choice(states) if states else None
    if kind == "add state" or state is None:
        doc.add_state(rng.uniform(0, 900), rng.uniform(0, 900), state_id=f"New{n}")
    elif kind == "add child":
        doc.add_state(state.x, state.y, parent_id=state.id, state_id=f"Child{n}")
    elif kind == "delete":
        doc.remove_elements([rng.choice([state.id] + [t.id for t in transitions][:3])])
    elif kind == "rename":
        target = rng.choice([state.id] + [t.id for t in state.transitions])
        doc.rename(target, f"{target[:6]}R{n}")
    elif kind == "condition" and transitions:
        doc.set_condition(rng.choice(transitions).id, f"robot.x > {n}")
    elif kind == "add transition":
        doc.add_transition(state.id, rng.choice(states).id, f"robot.y < {n}")
    elif kind == "priority" and len(state.transitions) > 1:
        doc.move_transition(rng.choice(state.transitions).id,
                            rng.randrange(len(state.transitions)))
    elif kind == "add action":
        doc.add_action(state.id, rng.choice(["Kick", "Wave", "Kick"]),
                       rng.randrange(len(state.actions) + 1))
    elif kind == "remove action" and state.actions:
        doc.remove_action(state.id, rng.randrange(len(state.actions)))
    elif kind == "move action" and len(state.actions) > 1:
        doc.move_action(state.id, 0, len(state.actions) - 1)
    elif kind == "drop" and composites:
        into = rng.choice(composites)
        moved = [s.id for s in machine.states if s is not into
                 and into.id not in {d.id for d in s.walk()}][:rng.randint(1, 3)]
        if moved:
            doc.move_states({m: (into.x, into.y) for m in moved},
                            parents=dict.fromkeys(moved, into.id))
    elif kind == "to top" and machine.parent_of(state.id) is not None:
        doc.reparent_state(state.id, None)
    elif kind == "initial":
        doc.set_initial(state.id)
    elif kind == "note":
        doc.add_note(rng.uniform(0, 500), rng.uniform(0, 500), f"note {n}")
    elif kind == "note text" and machine.notes:
        doc.set_note_text(rng.choice(machine.notes).id, f"written {n}\nover two lines")
    elif kind == "machine name":
        doc.set_machine_name(f"Machine{n}")
    elif kind == "undo" and doc.undo_stack.canUndo():
        for _ in range(rng.randint(1, 3)):
            doc.undo_stack.undo()
    elif kind == "redo" and doc.undo_stack.canRedo():
        doc.undo_stack.redo()
    elif kind == "select":
        doc.select(rng.sample([s.id for s in states] + [t.id for t in transitions],
                              min(3, len(states))))
    elif kind == "platform":
        doc.set_platform(rng.choice(["soccer", None]))


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_edits_show_what_a_fresh_browser_shows(qtbot, seed):
    rng = random.Random(seed)
    doc = Document(random_machine(rng, n_states=40))
    browser = make_browser(qtbot, doc)
    for n in range(60):
        if n % 7 == 3 and n < 40:  # the user collapses a row (before filtering)
            rows = [item for key, item in browser._items.items()
                    if key and item.hasChildren()]
            if rows:
                browser.view.collapse(browser.proxy.mapFromSource(rng.choice(rows).index()))
        if n == 40 and seed == 3:
            QTest.keyClicks(browser.filter_edit, "1")
        random_edit(rng, doc, n)
        assert picture(browser) == fresh_picture(qtbot, doc, browser), f"after edit {n}"
