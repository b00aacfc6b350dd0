"""The semantic diff names each kind of change the way a user would, on hand-made pairs."""

from __future__ import annotations

import pytest
from designs import BASE, edit, machine

from fsc.diff import diff_lines, diff_machines, outline
from fsc.diff.semantic import solver_prover


def changes(old: str, new: str):
    return diff_machines(machine(old), machine(new))


def kinds(diff) -> list[tuple[str, str, str]]:
    return [(c.element, c.kind, c.id) for c in diff.changes]


def test_the_same_design_has_no_changes():
    diff = changes(BASE, BASE)
    assert diff.same and diff_lines(diff) == []


def test_an_added_state_and_its_transition():
    new = edit("</scxml>", """  <state id="Celebrate" x="700" y="100">
    <action id="Wait"/>
  </state>
</scxml>""")
    new = edit('<action id="Kick"/>', '<transition id="GoalT" event="" cond="robot.goal" '
               'target="Celebrate"/>\n    <action id="Kick"/>', new)
    diff = changes(BASE, new)
    assert kinds(diff) == [("state", "added", "Celebrate"), ("transition", "added", "GoalT")]
    assert diff_lines(diff) == [
        "state Celebrate added (top level; actions Wait)",
        "transition GoalT added: Kick -> Celebrate when robot.goal (priority 2 of 2)",
    ]
    assert diff.status_of_new() == {"Celebrate": "added", "GoalT": "added"}


def test_a_removed_state_takes_its_transitions_along():
    new = edit("""  <state id="Kick" x="500" y="100">
    <transition id="DoneT" event="" cond="!robot.ballknown" target="Search"/>
    <action id="Kick"/>
  </state>
""", "")
    new = edit('    <transition id="CloseT" event="" cond="robot.ball.distance &lt; threshold" '
               'target="Kick"/>\n', "", new)
    diff = changes(BASE, new)
    assert ("state", "removed", "Kick") in kinds(diff)
    assert ("transition", "removed", "DoneT") in kinds(diff)
    assert "transition CloseT removed (was GoTo -> Kick when robot.ball.distance < threshold)" \
        in diff_lines(diff)


def test_a_renamed_state_is_matched_by_its_structure():
    new = BASE.replace('"GoTo"', '"Approach"')  # its id and the transition into it
    diff = changes(BASE, new)
    assert kinds(diff) == [("state", "renamed", "Approach")]
    assert diff_lines(diff) == ["state GoTo renamed to Approach"]
    assert diff.matching.states["GoTo"] == "Approach"


def test_a_renamed_and_moved_state_with_renamed_transitions_is_still_matched():
    # every id of the state changed and it moved on the canvas: actions and the
    # transitions into and out of it (by their targets and conditions) still say who it is
    new = BASE.replace('"GoTo"', '"Approach"').replace('"LostT"', '"ApproachLostT"')
    new = edit('id="Approach" x="300" y="100"', 'id="Approach" x="320" y="180"', new)
    diff = changes(BASE, new)
    assert ("state", "renamed", "Approach") in kinds(diff)
    assert ("transition", "renamed", "ApproachLostT") in kinds(diff)
    assert not [c for c in diff.changes if c.kind in ("added", "removed")]
    assert diff.layout.moved == ["Approach"]


def test_a_state_moved_into_a_composite_state():
    new = edit("""  <state id="Kick" x="500" y="100">
    <transition id="DoneT" event="" cond="!robot.ballknown" target="Search"/>
    <action id="Kick"/>
  </state>
""", """  <state id="Attack" x="500" y="100" w="300" h="200">
    <state id="Kick" x="500" y="100">
      <transition id="DoneT" event="" cond="!robot.ballknown" target="Search"/>
      <action id="Kick"/>
    </state>
  </state>
""")
    diff = changes(BASE, new)
    assert ("state", "added", "Attack") in kinds(diff)
    assert "state Kick moved from top level to Attack" in diff_lines(diff)


def test_a_changed_condition_is_shown_as_condition_text():
    new = edit("robot.ball.distance &lt; threshold", "robot.ball.distance &lt;= 0.5")
    diff = changes(BASE, new)
    assert diff_lines(diff) == [
        "transition CloseT: condition robot.ball.distance < threshold -> "
        "robot.ball.distance <= 0.5"]
    assert diff.behaviour_changed


def test_a_condition_spelled_otherwise_is_not_a_change_of_behaviour():
    new = edit('cond="!robot.ballknown" target="Search"/>\n    <transition id="CloseT"',
               'cond="not robot.ballknown" target="Search"/>\n    <transition id="CloseT"')
    diff = changes(BASE, new)
    [change] = diff.changes
    assert change.kind == "condition" and change.id == "LostT"
    assert change.note == "the same expression spelled otherwise"
    assert not diff.behaviour_changed and not diff.same


def test_reordered_transitions_are_a_priority_change():
    lost = '    <transition id="LostT" event="" cond="!robot.ballknown" target="Search"/>\n'
    close = ('    <transition id="CloseT" event="" cond="robot.ball.distance &lt; threshold" '
             'target="Kick"/>\n')
    new = edit(lost + close, close + lost)
    diff = changes(BASE, new)
    assert kinds(diff) == [("state", "priority", "GoTo")]
    assert diff_lines(diff) == ["state GoTo: priorities LostT, CloseT -> CloseT, LostT"]


def test_a_transition_added_first_is_not_a_reordering_of_the_others():
    new = edit('    <transition id="LostT"', '    <transition id="StuckT" event="" '
               'cond="robot.stuck" target="Search"/>\n    <transition id="LostT"')
    diff = changes(BASE, new)
    assert kinds(diff) == [("transition", "added", "StuckT")]
    assert "(priority 1 of 3)" in diff_lines(diff)[0]


def test_a_changed_target_and_a_renamed_transition():
    new = edit('id="DoneT" event="" cond="!robot.ballknown" target="Search"',
               'id="FinishedT" event="" cond="!robot.ballknown" target="GoTo"')
    diff = changes(BASE, new)
    assert diff_lines(diff) == ["transition DoneT renamed to FinishedT",
                                "transition FinishedT: target Search -> GoTo"]


@pytest.mark.parametrize(("old", "new", "line"), [
    ('<action id="Kick"/>', '<action id="Kick"/>\n    <action id="Wait"/>',
     "state Kick: actions Kick -> Kick, Wait"),
    ('<action id="GoToPose"/>',
     '<action id="GoToPose">\n      <param name="speed" expr="0.5"/>\n    </action>',
     "state GoTo: actions GoToPose -> GoToPose(speed=0.5)"),
])
def test_actions_and_their_arguments(old, new, line):
    assert diff_lines(changes(BASE, edit(old, new))) == [line]


def test_changed_arguments_of_an_action():
    one = edit('<action id="GoToPose"/>',
               '<action id="GoToPose">\n      <param name="speed" expr="0.5"/>\n    </action>')
    two = edit('expr="0.5"', 'expr="robot.ball.distance / 2"', one)
    assert diff_lines(changes(one, two)) == [
        "state GoTo: actions GoToPose(speed=0.5) -> GoToPose(speed=robot.ball.distance / 2)"]


def test_constants_added_changed_and_removed():
    new = edit('<data id="threshold" expr="0.3"/>',
               '<data id="threshold" expr="0.4"/>\n    <data id="far" expr="6"/>')
    assert diff_lines(changes(BASE, new)) == ["constant threshold: 0.3 -> 0.4",
                                              "constant far = 6 added"]
    same_value = edit('expr="0.3"', 'expr="0.30"')
    assert changes(BASE, same_value).same
    removed = edit('    <data id="threshold" expr="0.3"/>\n', '')
    assert "constant threshold removed (was 0.3)" in diff_lines(changes(BASE, removed))


def test_design_name_and_initial_state():
    new = edit('initial="Search" name="Striker"', 'initial="GoTo" name="Forward"')
    assert diff_lines(changes(BASE, new)) == ["design renamed 'Striker' -> 'Forward'",
                                              "initial state Search -> GoTo"]


def test_layout_only_changes_are_one_line():
    new = edit('x="100" y="100"', 'x="150" y="120"')
    new = edit('x="500" y="100"', 'x="520" y="100"', new)
    diff = changes(BASE, new)
    assert diff.changes == [] and not diff.same and not diff.behaviour_changed
    assert diff_lines(diff) == ["layout only: 2 states moved (Search, Kick)"]


def test_json_form_lists_changes_and_renames():
    data = changes(BASE, BASE.replace('"GoTo"', '"Approach"')).to_json_dict()
    assert data["same"] is False and data["behaviour_changed"] is True
    assert data["renamed"] == {"states": {"GoTo": "Approach"}, "transitions": {}}
    assert data["changes"][0]["kind"] == "renamed"


def test_outline_reads_like_the_behaviour():
    text = outline(machine(BASE))
    assert text.splitlines()[:4] == [
        "design Striker: platform none, initial Search, step order act-decide",
        "constant threshold = 0.3",
        "state Search",
        "  actions SearchObject",
    ]
    assert "  2. CloseT -> Kick when robot.ball.distance < threshold" in text


def test_the_solver_notes_a_condition_rewritten_to_the_same_meaning():
    new = edit("robot.ball.distance &lt; threshold", "!(robot.ball.distance &gt;= threshold)")
    diff = diff_machines(machine(BASE), machine(new), prove_equivalent=solver_prover())
    [change] = diff.changes
    assert change.note == "proved equivalent by the solver"
    assert not diff.behaviour_changed
    assert diff_lines(diff) == [
        "transition CloseT: condition robot.ball.distance < threshold -> "
        "!(robot.ball.distance >= threshold) (proved equivalent by the solver)"]


def test_the_solver_gives_an_input_where_changed_conditions_differ():
    new = edit("robot.ball.distance &lt; threshold", "robot.ball.distance &lt;= threshold")
    diff = diff_machines(machine(BASE), machine(new), prove_equivalent=solver_prover())
    [change] = diff.changes
    assert change.behaviour and change.note == "they differ, e.g. when robot.ball.distance = 0.3"
