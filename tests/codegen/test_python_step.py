"""The generated Python step: plain code over the active leaf (an ``if`` chain for few leaves,
a table of per-leaf functions for many) run over each controller's own namespace, records
built only when asked, one ``try`` around the step and the culprit found from the failing line
only when something fails."""

from __future__ import annotations

import random

import pytest

from fsc.codegen import generate
from fsc.codegen.backends import load_python_controller
from fsc.engine import Engine
from fsc.model import Action, Machine, State, Transition
from helpers.machines import BOOL_FIELDS


def controller_of(machine, tmp_path, profile=None):
    result = generate(machine, "python", tmp_path / "out", profile=profile)
    return load_python_controller(result), result


def ring(n: int) -> Machine:
    """``n`` states in groups of four inside composites; each leaf moves on or jumps back, its
    group leaves on a flag (an ancestor's transition), every fourth leaf holds a targetless
    and an unconditional transition."""
    groups = []
    for g in range(n // 4):
        leaves = []
        for k in range(4):
            i = 4 * g + k
            transitions = [Transition(f"On{i}", f"L{(i + 1) % n}", "robot.b0 && !robot.b1"),
                           Transition(f"Back{i}", f"L{(i * 7) % n}", "robot.b2 && robot.b3")]
            if k == 3:
                transitions += [Transition(f"Hold{i}", None, "robot.b1"),
                                Transition(f"Always{i}", f"L{(i + 5) % n}", "")]
            leaves.append(State(f"L{i}", actions=[Action("Kick")], transitions=transitions))
        groups.append(State(f"G{g}", children=leaves, actions=[Action("Wait")],
                            transitions=[Transition(f"Out{g}", f"G{(g + 3) % (n // 4)}",
                                                    "robot.b1 && robot.b3")]))
    return Machine("Ring", states=groups)


def test_a_machine_of_many_leaves_steps_through_a_table_and_agrees_with_the_engine(tmp_path):
    rng = random.Random(3)
    machine = ring(80)
    (controller_class, actions), result = controller_of(machine, tmp_path)
    source = (tmp_path / "out" / f"{result.program}_controller.py").read_text()
    assert "table = (leaf_0, leaf_1, " in source and "\ndef leaf_79():" in source
    fields = [f.removeprefix("robot.") for f in BOOL_FIELDS]
    inputs = [{f: rng.random() < 0.5 for f in fields} for _ in range(400)]
    expected = [r.to_json_dict() for r in Engine(machine, explain=True).run(inputs=inputs)]
    assert len({line["state"] for line in expected}) > 30
    plain = controller_class(actions).run(inputs)
    assert plain == [{k: v for k, v in line.items() if k != "checked"} for line in expected]
    assert controller_class(actions).run(inputs, explain=True) == expected


def test_step_returns_the_transition_and_step_record_builds_the_line(tmp_path):
    machine = Machine("Two", states=[
        State("A", actions=[Action("Go")], transitions=[Transition("AB", "B", "robot.go")]),
        State("B", transitions=[Transition("Stay", None, "")])])
    (controller_class, actions), _ = controller_of(machine, tmp_path)
    controller = controller_class(actions)
    controller.robot.set("go", False)
    assert controller.step() is None
    controller.robot.set("go", True)
    assert controller.step() == "AB"
    assert controller.active_state == "B"
    assert controller.step() == "Stay"  # targetless: stays
    controller.reset()
    assert controller.active_state == "A"
    assert controller.step_record() == {"step": 0, "state": "A", "active": ["A"],
                                        "actions": ["Go"], "transition": "AB"}
    assert controller.step_record(explain=True) == {
        "step": 1, "state": "B", "active": ["B"], "actions": [], "transition": "Stay",
        "checked": [["Stay", True]]}


def test_two_controllers_of_one_module_keep_their_own_state_and_robot(tmp_path):
    machine = Machine("Two", states=[
        State("A", transitions=[Transition("AB", "B", "robot.go")]), State("B")])
    (controller_class, actions), _ = controller_of(machine, tmp_path)
    first, second = controller_class(actions), controller_class(actions)
    first.robot.set("go", True)
    second.robot.set("go", False)
    assert (first.step(), second.step()) == ("AB", None)
    assert (first.active_state, second.active_state) == ("B", "A")


@pytest.mark.parametrize("n_states", [3, 40])  # the if chain and the table
def test_a_failing_action_or_condition_names_step_state_and_element(tmp_path, n_states):
    states = [State(f"S{i}", actions=[Action("Go" if i == 2 else "Wait")],
                    transitions=[Transition(f"T{i}", f"S{(i + 1) % n_states}",
                                            "robot.ok" if i != 1 else "robot.x > 1 / robot.d")])
              for i in range(n_states)]
    machine = Machine("Failing", states=states)
    (controller_class, actions), _ = controller_of(machine, tmp_path)

    def go(robot):
        raise RuntimeError("motor stalled")

    actions.Go = go
    controller = controller_class(actions)
    controller.robot.set("ok", True)
    controller.robot.set("x", 0.0)
    controller.robot.set("d", 0.0)
    controller.step()  # S0 -> S1
    from fsc_runtime import ControllerError

    with pytest.raises(ControllerError, match="^state S1: transition T1: .*zero"):
        controller.step()
    controller.robot.set("d", 1.0)
    controller.robot.set("x", 2.0)
    controller.step()  # S1 -> S2
    with pytest.raises(ControllerError, match="^state S2: action Go failed: motor"):
        controller.step()
    controller.reset()  # numbered by step_record, in both steps
    for explain in (False, True):
        controller.robot.set("d", 0.0)
        controller.step_record(explain)
        with pytest.raises(ControllerError, match="^step 1: state S1: transition T1: "):
            controller.step_record(explain)
        controller.robot.set("d", 1.0)
        controller.step_record(explain)
        with pytest.raises(ControllerError, match="^step 3: state S2: action Go failed"):
            controller.step_record(explain)
        controller.reset()
