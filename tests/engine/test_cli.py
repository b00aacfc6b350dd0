"""``fsc run``: inputs held from line to line, trace out, explain, actions, errors, back ends."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from fsc.cli.main import cli
from fsc.trace import read_trace

REPO = Path(__file__).resolve().parents[2]
STRIKER = REPO / "examples" / "striker.fsc"

FLAT = """<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="Idle" name="Flat">
  <state id="Idle" x="0" y="0">
    <transition id="Start" event="" cond="robot.go &amp;&amp; robot.power.level &gt; 1"
                target="Busy"/>
    <action id="Beep"/>
  </state>
  <state id="Busy" x="0" y="0">
    <transition id="Stop" event="" cond="!robot.go" target="Idle"/>
    <action id="Work"/>
    <action id="Log"/>
  </state>
</scxml>
"""


def invoke(*args: str):
    return CliRunner().invoke(cli, ["run", *args], catch_exceptions=False)


def lines(*objects) -> str:
    return "".join(json.dumps(o) + "\n" for o in objects)


@pytest.fixture
def flat(tmp_path: Path) -> Path:
    path = tmp_path / "flat.fsc"
    path.write_text(FLAT, encoding="utf-8")
    return path


def test_run_prints_the_trace_and_inputs_hold_their_values(tmp_path, flat):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(lines({"go": True, "power": {"level": 0}}, {"power.level": 2}, {},
                            {"go": False}))
    result = invoke(str(flat), "--inputs", str(inputs))
    assert result.exit_code == 0, result.output
    assert [json.loads(line) for line in result.stdout.splitlines()] == [
        {"step": 0, "state": "Idle", "active": ["Idle"], "actions": ["Beep"],
         "transition": None},
        {"step": 1, "state": "Idle", "active": ["Idle"], "actions": ["Beep"],
         "transition": "Start"},
        {"step": 2, "state": "Busy", "active": ["Busy"], "actions": ["Work", "Log"],
         "transition": None},  # go is still true: Stop is false
        {"step": 3, "state": "Busy", "active": ["Busy"], "actions": ["Work", "Log"],
         "transition": "Stop"},
    ]


def test_steps_beyond_the_inputs_hold_the_last_values_and_trace_is_written(tmp_path, flat):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(lines({"go": True, "power.level": 5}))
    out = tmp_path / "trace.jsonl"
    result = invoke(str(flat), "--inputs", str(inputs), "--steps", "3", "--trace", str(out))
    assert result.exit_code == 0
    assert result.stdout == ""
    assert "3 steps written" in result.stderr
    assert [(r.state, r.transition) for r in read_trace(out)] == [
        ("Idle", "Start"), ("Busy", None), ("Busy", None)]


def test_explain_adds_every_condition_checked(tmp_path):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(lines({"ballknown": False}, {"ballknown": True}))
    result = invoke(str(STRIKER), "--inputs", str(inputs), "--explain")
    assert result.exit_code == 0
    checked = [json.loads(line)["checked"] for line in result.stdout.splitlines()]
    assert checked == [[["BallKnownT", False]], [["BallKnownT", True]]]


def test_platform_fields_start_at_their_defaults(tmp_path):
    # soccer: ball.distance starts at 10.0, so CloseEnoughT stays false without input.
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(lines({"ballknown": True}, {}, {}))
    result = invoke(str(STRIKER), "--inputs", str(inputs))
    states = [json.loads(line)["state"] for line in result.stdout.splitlines()]
    assert states == ["SearchBallState", "GoToBallState", "GoToBallState"]


def test_platform_refuses_unknown_fields_and_wrong_types(tmp_path):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(lines({"ballknown": True}, {"ball": {"distanse": 1.0}}))
    result = invoke(str(STRIKER), "--inputs", str(inputs))
    assert result.exit_code == 2
    assert (f"{inputs}:2: error: the platform 'soccer' declares no robot field 'ball.distanse'"
            in result.stderr)
    assert result.stdout == ""  # every input line is checked before the first step
    inputs.write_text(lines({"ballknown": 1}))
    result = invoke(str(STRIKER), "--inputs", str(inputs))
    assert result.exit_code == 2 and "'ballknown' is bool, not 1" in result.stderr


def test_without_platform_reading_a_field_never_given_is_an_error(tmp_path, flat):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(lines({"go": True}))
    result = invoke(str(flat), "--inputs", str(inputs))
    assert result.exit_code == 1
    assert ("step 0, state Idle: transition Start" in result.stderr
            and "robot field 'power' has no value" in result.stderr)


def test_actions_module_binds_python_actions(tmp_path, flat):
    module = tmp_path / "my_actions.py"
    module.write_text(
        "from fsc.engine import ActionRegistry\n"
        "actions = ActionRegistry()\n"
        "CALLS = []\n"
        "@actions.action\n"
        "def Beep(robot):\n"
        "    robot.set('go', True)  # an action may change the robot\n"
        "    robot.set('power.level', 9)\n"
        "actions.register('Work', lambda robot: None)\n"
        "actions.register('Log', lambda robot: None)\n")
    result = invoke(str(flat), "--steps", "2", "--actions", f"{module}:actions")
    assert result.exit_code == 0, result.stderr
    assert [json.loads(line)["transition"] for line in result.stdout.splitlines()] == [
        "Start", None]


@pytest.mark.parametrize("ref, words", [
    ("nocolon", "expected MODULE:REGISTRY"),
    ("no_such_module_xyz:actions", "cannot import no_such_module_xyz"),
    ("json:dumps", "has no mapping named 'dumps'"),
])
def test_bad_actions_reference_is_unusable_input(flat, ref, words):
    result = invoke(str(flat), "--steps", "1", "--actions", ref)
    assert result.exit_code == 2 and words in result.stderr


def test_bad_inputs_file_names_its_line(tmp_path, flat):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text('{"go": true}\n{"go": tru}\n')
    result = invoke(str(flat), "--inputs", str(inputs))
    assert result.exit_code == 2 and f"{inputs}:2:" in result.stderr
    inputs.write_text('{"go": "yes"}\n')
    result = invoke(str(flat), "--inputs", str(inputs))
    assert result.exit_code == 2 and "'go': 'yes' is not a number or true/false" in result.stderr


def test_raw_condition_design_cannot_run(tmp_path):
    path = tmp_path / "raw.fsc"
    path.write_text(FLAT.replace('cond="!robot.go"', 'cond="!robot.go()" lang="cpp"'))
    result = invoke(str(path), "--steps", "1")
    assert result.exit_code == 1
    assert f"{path}:9:" in result.stderr and "raw cpp code" in result.stderr


def test_unreadable_design_and_nothing_to_run(tmp_path, flat):
    result = invoke(str(tmp_path / "missing.fsc"), "--steps", "1")
    assert result.exit_code == 2 and "cannot read" in result.stderr
    result = invoke(str(flat))
    assert result.exit_code == 2 and "give --inputs" in result.stderr


def test_pretty_prints_a_table(tmp_path, flat):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(lines({"go": False}))
    result = invoke(str(flat), "--inputs", str(inputs), "--pretty")
    assert result.exit_code == 0
    assert "Idle" in result.stdout and "step" in result.stdout and "{" not in result.stdout


def test_actions_are_for_the_engine_back_end_only(flat):
    result = invoke(str(flat), "--steps", "1", "--backend", "python", "--actions", "x:y")
    assert result.exit_code == 2 and "--backend engine only" in result.stderr


def test_python_back_end_gives_the_engines_trace(tmp_path):
    pytest.importorskip("fsc.codegen.backends")  # the code generation part provides it
    import random

    rng = random.Random(7)
    fields = ("whistle", "ballknown", "restart", "stumbled")
    steps = [{**{f: False for f in fields}, "ball.distance": 1.0}] + [
        {f: rng.random() < 0.3 for f in fields if rng.random() < 0.5}
        | {"ball": {"distance": rng.random() * 2}} for _ in range(30)]
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(lines(*steps))
    design = str(REPO / "tests" / "data" / "nested.fsc")
    engine = invoke(design, "--inputs", str(inputs), "--explain")
    python = invoke(design, "--inputs", str(inputs), "--explain", "--backend", "python")
    assert engine.exit_code == python.exit_code == 0, python.stderr
    assert engine.stdout == python.stdout
    assert len({json.loads(line)["state"] for line in engine.stdout.splitlines()}) > 2


def test_unknown_platform_is_a_design_error_at_its_attribute(tmp_path):
    path = tmp_path / "nope.fsc"
    path.write_text(STRIKER.read_text().replace('platform="soccer"', 'platform="nope"'))
    result = invoke(str(path), "--steps", "1")
    assert result.exit_code == 1
    assert f"{path}:2:" in result.stderr and "no platform 'nope'" in result.stderr
