"""Engine.state_clock() describes the chain whose actions ran in the last step (its record's
``active``): what the designer's Run panel and trace table show next to each step."""

from __future__ import annotations

import pytest

from fsc.engine import Engine
from fsc.io.fsc_format import read_fsc_bytes


def machine(body: bytes, order: bytes = b""):
    return read_fsc_bytes(b'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0"'
                          + order + b">" + body + b"</scxml>").machine


NESTED = b'''<state id="P" initial="C"><state id="C">
<transition id="T" cond="state.steps &gt;= 1" target="D"/><action id="Y"/></state>
<state id="D"><action id="X"/></state></state>'''


def test_after_a_transition_the_clock_is_the_chain_that_ran():
    engine = Engine(machine(NESTED))
    engine.step()
    assert engine.step() == "T"  # C ran in step 1 and left; D runs from step 2
    assert engine.last_record.active == ("P", "C")
    assert engine.state_clock() == (("P", pytest.approx(0.01), 1), ("C", pytest.approx(0.01), 1))
    engine.step()
    assert engine.state_clock() == (("P", pytest.approx(0.02), 2), ("D", 0.0, 0))


def test_in_decide_act_the_clock_is_the_chain_the_transition_entered():
    engine = Engine(machine(NESTED, b' order="decide-act"'))
    engine.step()
    assert engine.step() == "T"  # decided first in step 1, then D's actions ran
    assert engine.last_record.active == ("P", "D")
    assert engine.state_clock() == (("P", pytest.approx(0.01), 1), ("D", 0.0, 0))
