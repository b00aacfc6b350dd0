"""Explain mode ("why did it (not) switch?"), listeners, robots of every kind, action registry."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from fsc.engine import ActionRegistry, Engine
from fsc.model import Action, Constant, Machine, State, Transition


def striker() -> Machine:
    return Machine("Striker", constants=[Constant("threshold", "0.3")], states=[
        State("Search", actions=[Action("SearchObject")], transitions=[
            Transition("BallKnownT", "Go", "robot.ballknown"),
        ]),
        State("Go", actions=[Action("GoToPose")], transitions=[
            Transition("LostT", "Search", "!robot.ballknown"),
            Transition("CloseEnoughT", "Kick", "robot.ball.distance < threshold"),
        ]),
        State("Kick", actions=[Action("Kick")], transitions=[Transition("DoneT", "Search")]),
    ])


def robot(ballknown=False, distance=1.0):
    return SimpleNamespace(ballknown=ballknown, ball=SimpleNamespace(distance=distance))


def test_explain_lists_every_condition_evaluated_in_order_with_its_value():
    r = robot()
    engine = Engine(striker(), robot=r, explain=True)
    steps = []
    for known, distance in [(False, 1.0), (True, 1.0), (True, 1.0), (True, 0.1), (True, 0.1)]:
        r.ballknown, r.ball.distance = known, distance
        record = engine.step_record()
        steps.append((record.state, record.checked))
    assert steps == [
        ("Search", (("BallKnownT", False),)),
        ("Search", (("BallKnownT", True),)),
        ("Go", (("LostT", False), ("CloseEnoughT", False))),  # why it did not switch
        ("Go", (("LostT", False), ("CloseEnoughT", True))),
        ("Kick", (("DoneT", True),)),
    ]
    assert engine.last_record.to_json_dict()["checked"] == [["DoneT", True]]


def test_explain_can_be_switched_on_and_off_keeping_the_position():
    r = robot(ballknown=True)
    engine = Engine(striker(), robot=r)
    assert engine.step_record().checked is None
    engine.explain = True
    record = engine.step_record()
    assert (record.step, record.state, record.checked) == (1, "Go", (("LostT", False),
                                                                      ("CloseEnoughT", False)))
    engine.explain = False
    record = engine.step_record()
    assert (record.step, record.state, record.checked) == (2, "Go", None)
    assert "checked" not in record.to_json_dict()


def test_listeners_see_every_step_and_every_transition_and_can_be_removed():
    r = robot(ballknown=True, distance=0.1)
    engine = Engine(striker(), robot=r)
    steps, transitions = [], []
    remove = engine.add_listener(on_step=steps.append,
                                 on_transition=lambda rec: transitions.append(
                                     (rec.transition, engine.active_state)))
    for _ in range(4):
        engine.step()
    assert [s.step for s in steps] == [0, 1, 2, 3]
    assert [s.state for s in steps] == ["Search", "Go", "Kick", "Search"]
    # on_transition runs once the engine is in the new configuration.
    assert transitions == [("BallKnownT", "Go"), ("CloseEnoughT", "Kick"),
                           ("DoneT", "Search"), ("BallKnownT", "Go")]
    remove()
    engine.step()
    assert len(steps) == 4 and len(transitions) == 4


def test_listeners_and_explain_together():
    engine = Engine(striker(), robot=robot(), explain=True)
    seen = []
    engine.add_listener(on_step=lambda rec: seen.append(rec.checked))
    engine.step()
    assert seen == [(("BallKnownT", False),)]


def test_without_bindings_actions_are_recorded_and_not_run():
    engine = Engine(striker(), robot=robot())
    assert engine.step_record().actions == ("SearchObject",)


def test_registry_decorator_and_mapping_bind_actions_that_receive_the_robot():
    calls = []
    registry = ActionRegistry({"Kick": lambda r: calls.append(("Kick", r))})

    @registry.action
    def SearchObject(r):
        calls.append(("SearchObject", r))
        r.ballknown = True  # actions may act on the robot; conditions then see it

    @registry.action("GoToPose")
    def go(r):
        calls.append(("GoToPose", r))
        r.ball.distance = 0.0

    assert sorted(registry) == ["GoToPose", "Kick", "SearchObject"] and len(registry) == 3
    r = robot()
    engine = Engine(striker(), robot=r, actions=registry)
    assert [engine.step() for _ in range(3)] == ["BallKnownT", "CloseEnoughT", "DoneT"]
    assert calls == [("SearchObject", r), ("GoToPose", r), ("Kick", r)]
    with pytest.raises(TypeError, match="not callable"):
        registry.register("Wait", 3)
    with pytest.raises(ValueError, match="not a valid identifier"):
        registry.register("no way", print)


def test_dict_robots_are_read_live_and_actions_get_the_dict():
    seen = []
    data = {"ballknown": False, "ball": {"distance": 1.0}}
    engine = Engine(striker(), robot=data, actions={
        "SearchObject": seen.append, "GoToPose": seen.append, "Kick": seen.append})
    assert engine.step() is None
    data["ballknown"] = True  # the engine reads the dict as it is now
    assert engine.step() == "BallKnownT"
    data["ball"]["distance"] = 0.2
    assert engine.step() == "CloseEnoughT"
    assert all(s is data for s in seen)


def test_attaching_another_robot():
    engine = Engine(striker(), robot=robot())
    engine.step()
    engine.robot = robot(ballknown=True)
    assert engine.step() == "BallKnownT"


def test_two_engines_of_one_design_are_independent():
    a = Engine(striker(), robot=robot(ballknown=True))
    b = Engine(striker(), robot=robot())
    a.step()
    b.step()
    assert (a.active_state, b.active_state) == ("Go", "Search")
    assert isinstance(a, Engine) and type(a) is not type(b)


def test_platform_functions_are_called_through_the_functions_option():
    from fsc.platform.profile import parse_profile

    profile = parse_profile(
        'name = "p"\n[robot]\nx = { type = "float" }\n'
        '[functions]\nnear = { params = ["float"], returns = "bool" }\n'
        '[actions]\nWait = "wait"\n')
    m = Machine("M", states=[State("A", transitions=[Transition("T", "B", "near(robot.x)")]),
                             State("B")])
    engine = Engine(m, profile=profile, functions={"near": lambda v: v < 1})
    engine.robot.set("x", 0.5)
    assert engine.step() == "T"
