"""The engine's timed step (SPEC section 8): the host's time, resume and reset, the state
clock, error handling, and that designs without section 8 keep the plain step."""

import logging

import pytest

from fsc.engine import Engine, EngineError, StepError
from fsc.io.fsc_format import read_fsc_bytes

HEAD = b'<?xml version="1.0" encoding="UTF-8"?>\n<scxml xmlns="http://www.w3.org/2005/07/scxml"'


def machine(body: bytes, attrs: bytes = b""):
    result = read_fsc_bytes(HEAD + b' version="1.0"' + attrs + b">\n" + body + b"\n</scxml>\n")
    assert result.diagnostics == []
    return result.machine


TIMER = machine(b'''<state id="A"><transition id="T" cond="state.time &gt;= 0.3" target="B"/>
<action id="Tick"/></state><state id="B"><action id="Tock"/></state>''')


def test_the_host_gives_the_time():
    engine = Engine(TIMER)
    assert engine.timed is not None
    assert [engine.step(now) for now in (10.0, 10.2, 10.3, 10.4)] == [None, None, "T", None]
    assert engine.active_state == "B"


def test_time_going_backwards_is_an_error_and_the_step_is_not_made():
    engine = Engine(TIMER)
    engine.step(1.0)
    with pytest.raises(EngineError, match=r"step 1: time 0.5 s is earlier than the last "
                                          r"step's 1.0 s"):
        engine.step(0.5)
    assert engine.steps_done == 1
    engine.step(1.0)  # the same time again is fine
    assert engine.steps_done == 2


def test_without_a_time_step_k_is_k_times_the_period():
    engine = Engine(TIMER)  # no platform: period 0.01
    taken = [engine.step() for _ in range(32)]
    assert taken.index("T") == 30  # 30 * 0.01 = 0.3 exactly as doubles compare
    assert 30 * 0.01 >= 0.3


def test_state_clock_reports_each_active_state():
    nested = machine(b'''<state id="P" initial="C"><state id="C">
<transition id="T" cond="state.steps &gt;= 1" target="D"/></state>
<state id="D"><action id="X"/></state></state>''')
    engine = Engine(nested)
    assert engine.state_clock() == ()
    engine.step()
    engine.step()  # T taken: D entered at step 2
    engine.step()
    assert engine.state_clock() == (("P", pytest.approx(0.02), 2), ("D", 0.0, 0))


def test_resume_and_reset_start_the_clock_again():
    engine = Engine(TIMER)
    engine.step(5.0)
    engine.resume("A", step=7)
    engine.step(1.0)  # a new run: an earlier time is fine
    assert engine.state_clock() == (("A", 0.0, 0),)
    assert engine.last_record is not None and engine.last_record.step == 7
    engine.reset()
    assert [engine.step() for _ in range(31)][-1] == "T"


def test_listeners_and_explain_pass_the_time_on():
    engine = Engine(TIMER, explain=True)
    seen = []
    engine.add_listener(on_step=seen.append)
    engine.step(0.0)
    engine.step(0.3)
    assert [r.transition for r in seen] == [None, "T"]
    assert seen[1].checked == (("T", True),)
    engine.explain = False
    engine.step(0.4)
    assert seen[-1].state == "B"


def test_a_failing_parameter_is_reported_as_its_action():
    design = machine(b'''<state id="A"><action id="Go"><param name="x" expr="1 / robot.d"/>
</action></state>''')
    engine = Engine(design, robot={"d": 0})
    with pytest.raises(StepError, match="action Go raised ZeroDivisionError"):
        engine.step()


def test_on_error_log_records_an_empty_args_for_a_failed_parameter(caplog):
    design = machine(b'''<state id="A"><action id="Go"><param name="x" expr="1 / robot.d"/>
</action></state>''')
    engine = Engine(design, robot={"d": 0}, on_error="log")
    with caplog.at_level(logging.ERROR, logger="fsc.engine"):
        record = engine.step_record()
    assert record.args == ({},) and engine.error_count == 1


def test_actions_receive_their_parameters_as_keywords():
    design = machine(b'''<state id="A"><action id="Go"><param name="x" expr="robot.d + 1"/>
<param name="fast" expr="state.steps &gt; 0"/></action></state>''')
    calls = []
    engine = Engine(design, robot={"d": 2}, actions={"Go": lambda r, **kw: calls.append(kw)})
    engine.step()
    engine.step()
    assert calls == [{"x": 3, "fast": False}, {"x": 3, "fast": True}]


def test_a_design_without_section_8_keeps_the_plain_step():
    plain = machine(b'<state id="A"><transition id="T" cond="robot.x" target="A"/></state>')
    assert Engine(plain).timed is None


def test_run_refuses_time_going_backwards_in_inputs():
    engine = Engine(TIMER)
    with pytest.raises(EngineError, match="inputs line 2: '@time' goes backwards"):
        engine.run(inputs=[{"@time": 1.0}, {"@time": 0.5}])


def test_an_unresolved_include_is_refused_with_its_place():
    from fsc.engine import EngineLoadError

    design = machine(b'<state id="A" src="getup.fsc"/>')
    with pytest.raises(EngineLoadError, match="state A: it reuses 'getup.fsc'") as caught:
        Engine(design, file="d.fsc")
    assert (caught.value.line, caught.value.column) == (3, 20)
