"""RunSession.input_values(): the robot's input fields after each step, whatever the source,
as the trace table's input columns and the live link's "inputs" show them."""

from __future__ import annotations

from pathlib import Path

from fsc.app.design import open_design
from fsc.io.fsc_format import read_fsc_bytes
from fsc.run import ManualSource, RecordedSource, RunSession

STRIKER = Path(__file__).resolve().parents[2] / "examples" / "striker.fsc"


def test_recorded_inputs_give_every_profile_field_with_the_last_value_held(tmp_path):
    opened = open_design(STRIKER)
    lines = [{"ballknown": False, "ball.distance": 3.0}, {"ballknown": True}, {}]
    session = RunSession(opened.machine, opened.profile, RecordedSource(tmp_path / "in.jsonl",
                                                                        lines))
    seen = []
    while not session.step().finished:
        seen.append(session.input_values())
    assert [v["ballknown"] for v in seen] == [False, True, True]
    assert [v["ball.distance"] for v in seen] == [3.0, 3.0, 3.0]
    assert list(seen[0]) == list(opened.profile.fields)  # every field, in the profile's order
    assert seen[0]["goal.distance"] == 10.0  # a default the profile gives


def test_without_a_platform_the_fields_the_conditions_read_once_given():
    machine = read_fsc_bytes(
        b'<?xml version="1.0" encoding="UTF-8"?>\n'
        b'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" name="M">\n'
        b'  <state id="A"><transition id="T" event="" cond="robot.go &amp;&amp; robot.v &gt; 1"'
        b' target="B"/></state>\n'
        b'  <state id="B"/>\n'
        b'</scxml>\n').machine
    source = ManualSource()
    session = RunSession(machine, None, source)
    assert session.input_values() == {"go": False, "v": 0.0}  # the manual robot's start
    source.set("v", 2.5)
    session.step()
    assert session.input_values() == {"go": False, "v": 2.5}
