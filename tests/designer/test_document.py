"""Document and commands: every edit is one undoable command; refused edits change nothing."""

from __future__ import annotations

import copy

import pytest

from fsc.designer.document import Document
from fsc.errors import ModelError
from fsc.model import Action, Machine, State, Transition


def striker() -> Machine:
    return Machine(
        name="Striker", initial="Search", platform=None,
        states=[
            State("Search", 100, 100, actions=[Action("SearchObject")],
                  transitions=[Transition("BallKnownT", "GoTo", "robot.ballknown")]),
            State("GoTo", 300, 100, actions=[Action("GoToPose")],
                  transitions=[Transition("CloseT", "Kick", "robot.ball.distance < 0.3")]),
            State("Kick", 300, 300, actions=[Action("Kick")],
                  transitions=[Transition("LostT", "Search", "!robot.ballknown")]),
        ])


@pytest.fixture
def doc(qapp):
    return Document(striker())


def test_every_edit_is_one_undo_step_and_undo_restores_exactly(doc):
    original = copy.deepcopy(doc.machine)
    edits = [
        lambda: doc.add_state(10, 20),
        lambda: doc.rename("Kick", "KickBall"),
        lambda: doc.move_states({"GoTo": (400, 120)}),
        lambda: doc.add_transition("GoTo", "GoTo"),
        lambda: doc.set_condition("CloseT", "robot.ball.distance < 0.5"),
        lambda: doc.move_transition("T1", 0),
        lambda: doc.set_target("BallKnownT", "KickBall"),
        lambda: doc.add_action("Search", "Turn"),
        lambda: doc.move_action("Search", 1, 0),
        lambda: doc.remove_action("Search", 1),
        lambda: doc.set_initial("GoTo"),
        lambda: doc.set_machine_name("Goalie"),
        lambda: doc.set_constant("threshold", "0.3"),
        lambda: doc.remove_elements(["Search"]),
    ]
    for n, edit in enumerate(edits, 1):
        edit()
        assert doc.undo_stack.count() == n
    changed = copy.deepcopy(doc.machine)
    assert changed != original
    assert doc.machine.find_state("Search") is None
    # the transition into the deleted state went with it
    assert all(t.target != "Search" for _, t in doc.machine.all_transitions())
    while doc.undo_stack.canUndo():
        doc.undo_stack.undo()
    assert doc.machine == original
    while doc.undo_stack.canRedo():
        doc.undo_stack.redo()
    assert doc.machine == changed


@pytest.mark.parametrize("edit", [
    lambda d: d.rename("Kick", "GoTo"),
    lambda d: d.rename("Kick", "9lives"),
    lambda d: d.rename("Kick", "CloseT"),
    lambda d: d.rename("CloseT", "LostT"),
    lambda d: d.add_state(0, 0, state_id="Search"),
    lambda d: d.add_transition("Search", "Nowhere"),
    lambda d: d.move_transition("CloseT", 3),
    lambda d: d.set_constant("x", "abc"),
    lambda d: d.remove_elements(["Search", "Ghost"]),
    lambda d: d.reparent_state("Search", "Search"),
    lambda d: d.add_action("Search", "not an id"),
])
def test_refused_edit_changes_nothing_and_pushes_nothing(doc, edit):
    before = copy.deepcopy(doc.machine)
    with pytest.raises(ModelError):
        edit(doc)
    assert doc.machine == before
    assert doc.undo_stack.count() == 0


def test_moves_with_one_merge_key_are_one_undo_step(doc):
    for step in range(1, 6):
        doc.move_states({"Search": (100 + 10 * step, 100)}, merge_key="drag1")
    doc.move_states({"Search": (300, 100)}, merge_key="drag2")
    assert doc.undo_stack.count() == 2
    doc.undo_stack.undo()
    assert doc.machine.state("Search").x == 150
    doc.undo_stack.undo()
    assert doc.machine.state("Search").x == 100


def test_composite_move_and_reparent_undo_exactly(doc):
    doc.add_state(500, 500, state_id="Box")
    doc.reparent_state("GoTo", "Box")
    doc.reparent_state("Kick", "Box")
    doc.set_initial("Kick")
    before = copy.deepcopy(doc.machine)
    assert doc.machine.state("Box").initial == "Kick"
    # moving the container and a child in one drag: each ends where it was dragged
    doc.move_states({"Box": (600, 500), "Kick": (400, 300)})
    assert (doc.machine.state("Kick").x, doc.machine.state("GoTo").x) == (400, 400)
    doc.undo_stack.undo()
    assert doc.machine == before
    doc.reparent_state("Kick", None)
    assert doc.machine.state("Box").initial is None
    doc.undo_stack.undo()
    assert doc.machine == before


def test_selection_follows_rename_and_drops_deleted(doc, qtbot):
    doc.select(["Kick", "CloseT"])
    with qtbot.waitSignal(doc.selectionChanged):
        doc.rename("Kick", "KickBall")
    assert doc.selected_ids() == ["KickBall", "CloseT"]
    doc.remove_elements(["CloseT"])
    assert doc.selected_ids() == ["KickBall"]
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert doc.kind_of("Kick") == "state"
    assert doc.selected_ids() == ["Kick"]


def test_modified_signal_follows_the_clean_state(doc, qtbot):
    assert not doc.is_modified()
    with qtbot.waitSignal(doc.modifiedChanged) as blocker:
        doc.add_state(0, 0)
    assert blocker.args == [True] and doc.is_modified()
    with qtbot.waitSignal(doc.modifiedChanged) as blocker:
        doc.undo_stack.undo()
    assert blocker.args == [False]


def test_change_reports_geometry_only_for_moves(doc):
    seen = []
    doc.modelChanged.connect(seen.append)
    doc.move_states({"Kick": (0, 0)})
    assert seen[-1].geometry == {"Kick"} and not seen[-1].structure
    doc.set_condition("CloseT", "true")
    assert seen[-1].content == {"CloseT"} and not seen[-1].structure
    doc.add_state(1, 1)
    assert seen[-1].structure


def test_set_actions_is_one_macro(doc):
    doc.set_actions("Search", ["Turn", "SearchObject", "Beep"])
    assert [a.id for a in doc.machine.state("Search").actions] == ["Turn", "SearchObject", "Beep"]
    assert doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert [a.id for a in doc.machine.state("Search").actions] == ["SearchObject"]
