"""Load errors (the design cannot run here) and step errors (an action or condition raised)."""

from __future__ import annotations

import logging

import pytest

from fsc.engine import ActionRegistry, Engine, EngineLoadError, StepError
from fsc.io.fsc_format import read_fsc_bytes
from fsc.model import Action, Machine, State, Transition

DESIGN = b"""<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" name="M">
  <state id="A" x="0" y="0">
    <transition id="Ok" event="" cond="robot.x" target="B"/>
    <transition id="Raw" event="" cond="%s" lang="cpp" target="B"/>
  </state>
  <state id="B" x="0" y="0"/>
</scxml>
"""


def machine_from(xml: bytes) -> Machine:
    return read_fsc_bytes(xml, file="m.fsc").machine


def test_raw_code_condition_is_refused_at_load_with_its_position():
    m = machine_from(DESIGN % b"robot.x &amp;&amp; system(&quot;rm -rf /&quot;)")
    with pytest.raises(EngineLoadError) as info:
        Engine(m, file="m.fsc")
    error = info.value
    assert (error.file, error.line, error.element) == ("m.fsc", 5, "Raw")
    assert error.column is not None
    assert "raw cpp code" in error.message and "cannot run" in error.message
    assert str(error).startswith(f"m.fsc:5:{error.column}: ")


@pytest.mark.parametrize("cond, words", [
    ("robot.x &&", "robot.x &&"),
    ("robot.__class__", "robot.__class__"),
    ("__import__(1)", "__import__"),
    ("robot.x; robot.y", "robot.x; robot.y"),
])
def test_condition_that_does_not_check_is_refused_with_line_and_column(cond, words):
    m = Machine("M", states=[State("A", transitions=[Transition("T", "A", cond)])])
    with pytest.raises(EngineLoadError) as info:
        Engine(m)
    assert info.value.element == "T"
    assert words in info.value.message


def test_error_column_points_into_the_condition_in_the_file():
    xml = DESIGN.replace(b'cond="robot.x"', b'cond="robot.x + "').replace(
        b'    <transition id="Raw" event="" cond="%s" lang="cpp" target="B"/>\n', b"")
    with pytest.raises(EngineLoadError) as info:
        Engine(machine_from(xml), file="m.fsc")
    line = xml.decode().splitlines()[3]
    assert info.value.line == 4
    # The column lies inside the cond attribute's value.
    value_start = line.index('cond="') + len('cond="') + 1
    assert value_start <= info.value.column <= value_start + len("robot.x + ")


@pytest.mark.parametrize("machine, words", [
    (Machine("M"), "no states"),
    (Machine("M", initial="Z", states=[State("A")]), "'Z' does not exist"),
    (Machine("M", states=[State("A", transitions=[Transition("T", "Nowhere")])]),
     "target 'Nowhere' does not exist"),
    (Machine("M", states=[State("A"), State("A")]), "two states have the id 'A'"),
    (Machine("M", states=[State("A", transitions=[Transition("T", "A"), Transition("T", "A")])]),
     "two transitions have the id 'T'"),
    (Machine("M", states=[State("P", initial="Q", children=[State("P1")])]),
     "initial child 'Q'"),
])
def test_structure_the_engine_cannot_run_is_refused(machine, words):
    with pytest.raises(EngineLoadError, match=words):
        Engine(machine)


def test_bindings_must_cover_every_action_of_the_design():
    m = Machine("M", states=[State("A", actions=[Action("Kick"), Action("Look")])])
    with pytest.raises(EngineLoadError, match="action Look has no Python binding"):
        Engine(m, actions={"Kick": print})
    with pytest.raises(EngineLoadError, match="not callable"):
        Engine(m, actions={"Kick": print, "Look": 3})


def striker(**kw) -> Engine:
    m = Machine("Striker", states=[
        State("Search", actions=[Action("Look"), Action("Turn")],
              transitions=[Transition("Seen", "Go", "robot.ball.distance / robot.scale > 1")]),
        State("Go", actions=[Action("Walk")], transitions=[Transition("Lost", "Search",
                                                                      "!robot.seen")]),
    ])
    return Engine(m, **kw)


def test_action_that_raises_names_step_state_and_action():
    calls = []
    actions = ActionRegistry({"Look": calls.append, "Walk": calls.append})

    @actions.action
    def Turn(robot):
        raise RuntimeError("motor stalled")

    engine = striker(actions=actions, robot={"ball": {"distance": 1.0}, "scale": 2.0})
    with pytest.raises(StepError) as info:
        engine.step_record()
    error = info.value
    assert (error.step, error.state, error.kind, error.element) == (0, "Search", "action", "Turn")
    assert str(error) == "step 0, state Search: action Turn raised RuntimeError: motor stalled"
    assert isinstance(error.__cause__, RuntimeError)
    assert len(calls) == 1  # Look ran before Turn failed
    assert engine.steps_done == 1  # the failed step was made, as far as it went


@pytest.mark.parametrize("chain_limit", [100, 0])
def test_a_bare_step_names_state_and_element_but_numbers_no_step(chain_limit):
    def stall(robot):
        raise RuntimeError("motor stalled")

    engine = striker(actions={"Look": stall, "Turn": stall, "Walk": stall},
                     robot={"ball": {"distance": 1.0}, "scale": 2.0}, chain_limit=chain_limit)
    with pytest.raises(StepError) as info:
        engine.step()  # the hand-written shape: no counter, so no number to give
    assert (info.value.step, info.value.state, info.value.element) == (None, "Search", "Look")
    assert str(info.value) == "state Search: action Look raised RuntimeError: motor stalled"
    assert engine.steps_done == 0 and engine.last_record is None


def test_condition_that_raises_names_step_state_transition_and_condition():
    robot = {"ball": {"distance": 1.0}, "scale": 2.0, "seen": True}
    engine = striker(robot=robot)
    engine.step_record()
    robot["scale"] = 0.0
    with pytest.raises(StepError) as info:
        engine.step_record()
    assert (info.value.step, info.value.state, info.value.element) == (1, "Search", "Seen")
    assert "condition 'robot.ball.distance / robot.scale > 1'" in str(info.value)
    assert "ZeroDivisionError" in str(info.value)


def test_unset_robot_field_is_named_with_the_step():
    engine = striker()  # no profile: the default robot has no fields until inputs give them
    engine.robot.apply({"scale": 1.0})
    with pytest.raises(StepError, match=r"step 0, state Search: transition Seen.*"
                                        r"robot field 'ball' has no value"):
        engine.step_record()
    engine.robot.apply({"ball.size": 1.0})
    with pytest.raises(StepError, match=r"step 1, state Search: transition Seen.*"
                                        r"robot field 'ball.distance' has no value"):
        engine.step_record()


def test_dict_robot_missing_key_is_named():
    engine = striker(robot={"ball": {}, "scale": 1.0})
    with pytest.raises(StepError, match="robot field 'ball.distance' has no value"):
        engine.step()


def test_on_error_log_logs_and_goes_on(caplog):
    def fail(robot):
        raise ValueError("no")

    walked = []
    robot = {"ball": {"distance": 3.0}, "scale": 0.0, "seen": True}
    engine = striker(actions={"Look": fail, "Turn": fail, "Walk": walked.append},
                     robot=robot, on_error="log")
    with caplog.at_level(logging.ERROR, logger="fsc.engine"):
        assert engine.step_record().transition is None  # both actions and the condition
        robot["scale"] = 1.0  # failed: the condition is false
        assert engine.step_record().transition == "Seen"
        engine.step_record()
    assert engine.error_count == 5
    assert walked == [robot]  # actions receive the robot itself, not a view
    messages = [r.getMessage() for r in caplog.records]
    assert messages[:3] == [
        "step 0, state Search: action Look raised ValueError: no",
        "step 0, state Search: action Turn raised ValueError: no",
        "step 0, state Search: transition Seen, condition 'robot.ball.distance / robot.scale"
        " > 1' raised ZeroDivisionError: float division by zero",
    ]
    assert engine.last_record.state == "Go"


def test_on_error_must_be_known():
    with pytest.raises(ValueError, match="on_error"):
        striker(on_error="ignore")


def test_explain_records_a_failed_condition_as_none_in_log_mode():
    robot = {"ball": {"distance": 3.0}, "scale": 0.0}
    engine = striker(robot=robot, explain=True, on_error="log")
    assert engine.step_record().checked == (("Seen", None),)


def test_failure_in_an_ancestor_action_names_the_leaf_and_the_owner():
    def fail(robot):
        raise KeyError("arm")

    m = Machine("M", states=[State("P", actions=[Action("Arm")], children=[State("P1")])])
    with pytest.raises(StepError) as info:
        Engine(m, actions={"Arm": fail}, chain_limit=0).step()
    assert (info.value.state, info.value.owner) == ("P1", "P")
    assert "action Arm (of state P)" in str(info.value)
