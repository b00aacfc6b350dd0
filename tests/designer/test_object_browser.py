"""The object browser: the machine's tree, its filter, and selection in step both ways."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt

from fsc.designer.object_browser import KIND_ROLE, ObjectBrowser
from fsc.designer.property_browser import PropertyBrowser
from helpers.panels import click_index, find_row


@pytest.fixture
def browser(doc, qtbot):
    widget = ObjectBrowser(doc)
    qtbot.addWidget(widget)
    widget.resize(400, 600)
    widget.show()
    return widget


def shown(browser) -> list[str]:
    """Display texts of the rows the view shows, depth first, indented by depth."""
    proxy, lines = browser.proxy, []

    def visit(parent, depth):
        for row in range(proxy.rowCount(parent)):
            index = proxy.index(row, 0, parent)
            lines.append("  " * depth + index.data())
            visit(index, depth + 1)

    visit(browser.view.rootIndex(), 0)
    return lines


def test_tree_shows_states_actions_transitions_and_nesting(doc, browser):
    assert shown(browser) == [
        "Striker",
        "  Search", "    SearchObject", "    BallKnownT \u2192 GoTo",
        "  GoTo", "    GoToPose", "    CloseT \u2192 Kick", "    LostT \u2192 Search",
        "  Kick", "    Kick", "    DoneT \u2192 Search",
    ]
    doc.add_state(600, 600, state_id="Box")
    doc.reparent_state("Kick", "Box")
    assert shown(browser)[-4:] == ["  Box", "    Kick", "      Kick", "      DoneT \u2192 Search"]
    index = find_row(browser.proxy, "Box")
    assert index.data(KIND_ROLE) == "state"
    assert "composite" in index.siblingAtColumn(1).data()
    doc.undo_stack.undo()
    # undo puts Kick back at top level, where it was
    assert shown(browser)[-4:] == ["  Kick", "    Kick", "    DoneT \u2192 Search", "  Box"]


def test_filter_keeps_matches_with_their_ancestors(browser, qtbot):
    qtbot.keyClicks(browser.filter_edit, "kick")
    assert shown(browser) == ["Striker", "  GoTo", "    CloseT \u2192 Kick", "  Kick", "    Kick"]
    browser.filter_edit.clear()
    qtbot.keyClicks(browser.filter_edit, "distance")  # matches a condition in the details
    assert shown(browser) == ["Striker", "  GoTo", "    CloseT \u2192 Kick"]


def test_clicking_rows_selects_in_the_document(doc, browser, qtbot):
    click_index(qtbot, browser.view, find_row(browser.proxy, "CloseT \u2192 Kick"))
    assert doc.selected_ids() == ["CloseT"]
    click_index(qtbot, browser.view, find_row(browser.proxy, "Kick"),
                Qt.KeyboardModifier.ControlModifier)
    assert doc.selected_ids() == ["CloseT", "Kick"]
    # an action row selects its state
    click_index(qtbot, browser.view, find_row(browser.proxy, "SearchObject"))
    assert doc.selected_ids() == ["Search"]
    click_index(qtbot, browser.view, find_row(browser.proxy, "Striker"))
    assert doc.selected_ids() == [""]


def test_document_selection_and_the_property_browser_follow(doc, browser, qtbot):
    properties = PropertyBrowser(doc)
    qtbot.addWidget(properties)
    doc.select(["LostT"])  # as the scene would
    selected = [i.data() for i in browser.view.selectionModel().selectedRows(0)]
    assert selected == ["LostT \u2192 Search"]
    click_index(qtbot, browser.view, find_row(browser.proxy, "GoTo"))
    assert properties.state_id.text() == "GoTo"
    # renaming in the property browser renames the row and keeps it selected
    properties.state_id.setText("Approach")
    properties.state_id.editingFinished.emit()
    selected = [i.data() for i in browser.view.selectionModel().selectedRows(0)]
    assert selected == ["Approach"]
    assert "    BallKnownT \u2192 Approach" in shown(browser)


def test_edits_keep_the_rows_they_leave_alone_and_collapsed_rows_stay_collapsed(doc, browser):
    go_to = find_row(browser.proxy, "GoTo")
    browser.view.collapse(go_to)
    model_before = browser.model.item(0).child(1)
    doc.move_states({"GoTo": (500, 500)})
    assert browser.model.item(0).child(1) is model_before  # same items: no rebuild
    doc.add_action("Kick", "Celebrate")
    assert browser.model.item(0).child(1) is model_before  # GoTo's row was not touched
    assert "    Celebrate" in shown(browser)
    doc.add_state(700, 700, state_id="Other", parent_id="GoTo")  # a row under the collapsed
    assert not browser.view.isExpanded(find_row(browser.proxy, "GoTo"))
    doc.rename("GoTo", "Approach")  # the renamed row is the same, still collapsed
    assert browser.model.item(0).child(1) is model_before
    assert not browser.view.isExpanded(find_row(browser.proxy, "Approach"))
    assert browser.view.isExpanded(find_row(browser.proxy, "Kick"))


def test_enter_on_a_row_asks_to_show_its_element(doc, browser, qtbot):
    index = find_row(browser.proxy, "CloseT \u2192 Kick")
    browser.view.setFocus()
    browser.view.setCurrentIndex(index)
    with qtbot.waitSignal(browser.elementActivated) as activated:
        qtbot.keyClick(browser.view, Qt.Key.Key_Return)
    assert activated.args == ["CloseT"]


def test_actions_show_the_platforms_descriptions(doc, browser, qtbot):
    assert find_row(browser.proxy, "SearchObject").siblingAtColumn(1).data() == "action"
    doc.set_platform("soccer")
    details = find_row(browser.proxy, "SearchObject").siblingAtColumn(1).data()
    assert details == "action: " + doc.profile.actions["SearchObject"].description
    doc.add_action("Kick", "Moonwalk")
    assert find_row(browser.proxy, "Moonwalk").siblingAtColumn(1).data() == \
        "action: not declared by the platform"
    qtbot.keyClicks(browser.filter_edit, "body")  # finds actions by their description
    assert find_row(browser.proxy, "SearchObject") is not None
    assert find_row(browser.proxy, "Kick") is None
