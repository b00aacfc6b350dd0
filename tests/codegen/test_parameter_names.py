"""Action parameters named like a keyword of the target language (``from``, ``lambda``) or like
the robot argument the generated code passes first: generated code renames them there
(``from_``, ``robot_``), traces keep the design's names, and the program runs like the engine."""

from __future__ import annotations

import math

import pytest

from fsc.codegen import generate
from fsc.codegen.backends import load_python_controller, run_backend
from fsc.engine import Engine
from fsc.io.fsc_format import read_fsc

DESIGN = b'''<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" name="Keywords">
  <datamodel><data id="k" expr="2.0"/></datamodel>
  <state id="A">
    <transition id="T" event="" cond="robot.x &gt; k" target="B"/>
    <action id="Move">
      <param name="from" expr="k + 1"/>
      <param name="lambda" expr="robot.x * 2"/>
      <param name="robot" expr="robot.x"/>
    </action>
  </state>
  <state id="B">
    <transition id="U" event="" cond="robot.x &lt; k" target="A"/>
    <action id="Move">
      <param name="from" expr="k * 0.25"/>
      <param name="lambda" expr="robot.x * 1"/>
      <param name="robot" expr="robot.x - 4"/>
    </action>
  </state>
</scxml>
'''
INPUTS = [{"x": 1.0}, {"x": 2.5}, {"x": 3.0}, {"x": 1.5}, {"x": 1.0}]


@pytest.fixture
def design(tmp_path):
    path = tmp_path / "keywords.fsc"
    path.write_bytes(DESIGN)
    return read_fsc(path).machine, path


def engine_trace(machine, explain=False):
    return [r.to_json_dict() for r in Engine(machine, explain=explain).run(inputs=INPUTS)]


def test_generated_python_renames_keyword_parameters_and_traces_keep_their_names(tmp_path,
                                                                                 design):
    machine, path = design
    result = generate(machine, "python", tmp_path / "out", design_path=path)
    stub = (tmp_path / "out" / "actions.py").read_text()
    compile(stub, "actions.py", "exec")  # `def Move(robot, *, from, ...)` would not compile
    assert "def Move(robot, *, from_, lambda_, robot_):" in stub
    controller_class, actions = load_python_controller(result)
    calls = []

    def move(robot, *, from_, lambda_, robot_):
        calls.append((from_, lambda_, robot_))

    actions.Move = move
    assert controller_class(actions).run(INPUTS) == engine_trace(machine)
    assert calls == [(3.0, 2.0, 1.0), (3.0, 5.0, 2.5), (0.5, 3.0, -1.0), (0.5, 1.5, -2.5),
                     (3.0, 2.0, 1.0)]
    calls.clear()
    assert controller_class(actions).run(INPUTS, explain=True) == \
        engine_trace(machine, explain=True)  # the recording step passes them too
    assert len(calls) == len(INPUTS)


def test_generated_cpp_renames_them_too(tmp_path, design):
    machine, path = design
    got = run_backend("cpp", machine, None, INPUTS, None, path, workdir=tmp_path)
    want = engine_trace(machine)
    assert [{k: v for k, v in line.items() if k != "args"} for line in got] == \
        [{k: v for k, v in line.items() if k != "args"} for line in want]
    for mine, theirs in zip(got, want, strict=True):  # C++ prints 3.0 as 3
        assert [list(a) for a in mine["args"]] == [["from", "lambda", "robot"]]
        assert all(math.isclose(mine["args"][0][n], v) for n, v in theirs["args"][0].items())
