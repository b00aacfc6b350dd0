"""The .fsc dialect's SPEC section 8 parts: ``order``, ``src`` with constant overrides and
action ``<param>`` read into the model and written back byte for byte."""

from pathlib import Path

import pytest

from fsc.errors import ModelError
from fsc.io.fsc_format import read_fsc, read_fsc_bytes, write_fsc
from fsc.model import DECIDE_ACT, Action, Machine, Param, State

DATA = Path(__file__).parents[1] / "data"
EXAMPLES = Path(__file__).parents[2] / "examples"

V2 = b"""<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" order="decide-act">
  <state id="A" x="1" y="2">
    <transition id="T" event="" cond="state.time &gt;= 0.5" target="B"/>
    <action id="WalkTo">
      <param name="x" expr="robot.ball.x"/>
      <param name="speed" expr="0.5"/>
    </action>
    <action id="Stop"/>
  </state>
  <state id="B" x="1" y="2" src="getup.fsc">
    <param name="settle" expr="3"/>
    <transition id="U" event="" target="A"/>
  </state>
</scxml>
"""


def test_section_8_reads_into_the_model():
    machine = read_fsc_bytes(V2).machine
    assert machine.order == DECIDE_ACT and machine.step_order == DECIDE_ACT
    a, b = machine.states
    assert a.actions[0].params == [Param("x", "robot.ball.x"), Param("speed", "0.5")]
    assert a.actions[1].params == []
    assert b.src == "getup.fsc" and b.is_include
    assert b.overrides == [Param("settle", "3")]
    assert machine.uses_behaviour_v2()
    assert [s.id for s in machine.includes()] == ["B"]


def test_section_8_writes_back_byte_for_byte():
    assert write_fsc(read_fsc_bytes(V2).machine) == V2


def test_param_positions_are_kept_for_diagnostics():
    machine = read_fsc_bytes(V2).machine
    param = machine.states[0].actions[0].params[0]
    assert param.source is not None
    assert param.source.of("expr") == (6, 29)


def test_designs_without_section_8_write_back_unchanged():
    for path in sorted(DATA.glob("*.fsc")) + sorted(EXAMPLES.glob("*.fsc")):
        machine = read_fsc(path).machine
        assert not machine.uses_behaviour_v2(), path
        data = write_fsc(machine)
        assert write_fsc(read_fsc_bytes(data).machine) == data
        assert b"order=" not in data and b"src=" not in data and b"<param" not in data


def test_default_order_is_act_decide_and_not_written():
    machine = Machine(states=[State("A")])
    assert machine.step_order == "act-decide"
    assert b"order" not in write_fsc(machine)
    machine.set_order("act-decide")
    assert b'order="act-decide"' in write_fsc(machine)


def test_editing_operations_return_what_undo_needs():
    machine = Machine(states=[State("A", actions=[Action("Kick")]), State("B")])
    assert machine.set_action_param("A", 0, "strength", "0.8") is None
    assert machine.set_action_param("A", 0, "strength", "1") == "0.8"
    assert machine.states[0].actions[0].params == [Param("strength", "1")]
    assert machine.set_action_param("A", 0, "strength", None) == "1"
    assert machine.states[0].actions[0].params == []
    old = machine.set_action_params("A", 0, [Param("a", "1"), Param("b", "2")])
    assert old == [] and machine.states[0].actions[0].param("b") == Param("b", "2")
    assert machine.set_state_src("B", "getup.fsc") is None
    assert machine.set_override("B", "settle", "2") is None
    assert machine.set_override("B", "settle", None) == "2"
    assert machine.set_order("decide-act") is None
    assert machine.set_order(None) == "decide-act"


@pytest.mark.parametrize("call", [
    lambda m: m.set_order("decide-then-act"),
    lambda m: m.set_action_param("A", 0, "not an id", "1"),
    lambda m: m.set_action_param("A", 5, "x", "1"),
    lambda m: m.set_override("A", "settle", "robot.x"),
    lambda m: m.set_state_src("A", " "),
    lambda m: m.set_state_src("P", "getup.fsc"),
])
def test_bad_edits_are_refused_and_change_nothing(call):
    machine = Machine(states=[State("A", actions=[Action("Kick")]),
                              State("P", children=[State("C")])])
    before = write_fsc(machine)
    with pytest.raises(ModelError):
        call(machine)
    assert write_fsc(machine) == before
