"""XABSL import: every test file imports, every construct maps or is reported with its line,
the designs pass the checker against their generated profile, and an imported option runs in
the engine with the trace a direct interpretation of its XABSL decision trees gives."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from click.testing import CliRunner
from lark import Tree

from fsc.app.design import open_design
from fsc.cli.main import cli
from fsc.engine.core import Engine
from fsc.io.xabsl import import_xabsl, parse_file, write_import
from fsc.trace import InputRobot

DATA = Path(__file__).parents[1] / "data" / "import" / "xabsl"
SOURCES = [DATA / "kicker", DATA / "fetch", *sorted((DATA / "constructs").glob("*.xabsl"))]


@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.name)
def test_every_test_file_imports_and_checks_against_its_profile(source, tmp_path):
    result = import_xabsl(source)
    assert not [d for d in result.diagnostics if d.is_error]
    written = write_import(result, tmp_path)
    assert written[0].name.endswith(".platform.toml")
    for path in written[1:]:
        opened = open_design(path)
        assert opened.profile is not None
        errors = [d.format() for d in opened.diagnostics if d.is_error]
        assert errors == [], errors
        # laid out: no two top-level states share a place
        design = opened.design or opened.machine
        places = {(s.x, s.y) for s in design.states}
        assert len(places) == len(design.states)


def test_an_agent_folder_becomes_one_design_per_option_with_includes(tmp_path):
    result = import_xabsl(DATA / "kicker")
    assert sorted(result.designs) == ["approach", "kicker_root", "shoot"]
    root = result.designs["kicker_root"]
    assert root.order == "decide-act" and root.initial == "standing"
    playing = root.state("playing")
    assert playing.src == "approach.fsc"
    assert [(p.name, p.expr) for p in playing.overrides] == [("slow", "0.3")]
    # the common decision comes first in every state, a goto to the state itself is a stay
    assert [t.target for t in playing.transitions] == ["stopped", "standing", "standing"]
    assert [t.target for t in root.state("stopped").transitions] == ["standing"]
    approach = result.designs["approach"]
    assert [c.id for c in approach.constants] == ["slow"]
    walk = approach.state("walk")
    assert walk.transitions[2].cond == "!robot.seen.ball.visible && (state.time > 1.5)"
    assert [(a.id, [(p.name, p.expr) for p in a.params]) for a in walk.actions] == [
        ("set_legs_mode", [("value", "legs_mode_stepping")]),
        ("set_legs_speed", [("value", "slow")])]
    assert "seen.ball.bearing = { type = \"float\", min = -180.0, max = 180.0, unit = \"deg\"" \
        in result.profile_text
    assert "legs_mode_shooting = 2" in result.profile_text
    assert result.portable_transitions == result.transitions == 13


def test_constructs_without_a_portable_meaning_are_kept_raw_and_reported_at_their_line():
    source = DATA / "constructs" / "raw_code.xabsl"
    result = import_xabsl(source)
    reported = {(d.line, d.code) for d in result.diagnostics}
    assert reported == {(8, "raw-code"), (10, "raw-code"), (18, "raw-code"), (19, "raw-code"),
                        (27, "raw-code")}
    wait = result.designs["raw_code"].state("wait")
    assert [(t.cond, t.lang) for t in wait.transitions] == [
        ("(option_time > 2000)", "xabsl"), ("(action_done)", "xabsl")]
    assert result.raw == {"option_time": 1, "action_done": 1, "conditional expression ?:": 1,
                          "input symbol with parameters": 2}
    # the action arguments that do not map are kept as written in a note beside the state
    assert [n.text for n in result.designs["raw_code"].notes] == [
        "XABSL code not mapped (wait):\n18: head.tilt = (ball.near) ? 20 : 0;\n"
        "19: kick_with: power = distance.to(x = ball.x, y = ball.y)"]


def test_target_and_aborted_states_are_marked_and_action_done_reads_the_called_option():
    result = import_xabsl(DATA / "fetch")
    grab, fetch = result.designs["grab"], result.designs["fetch"]
    assert [(s.id, s.end) for s in grab.states] == [
        ("closing", None), ("holding", "target"), ("slipped", "aborted")]
    assert fetch.state("carrying").end == "target"
    grabbing = fetch.state("grabbing")
    assert grabbing.src == "grab.fsc"
    assert [(t.cond, t.lang) for t in grabbing.transitions] == [
        ("state.done", None), ("(state.aborted || (state.time > 5.0))", None)]
    assert not [d for d in result.diagnostics if d.code == "raw-code"]


def test_an_imported_caller_leaves_when_its_option_reaches_its_target(tmp_path):
    written = write_import(import_xabsl(DATA / "fetch"), tmp_path)
    opened = open_design(tmp_path / "fetch.fsc")
    assert opened.ok and written
    engine = Engine(opened.machine, profile=opened.profile)
    steps = [{}, {"gripper.closed": True}, {}, {"gripper.closed": False}]
    states = [(r.state, r.transition) for r in engine.run(inputs=steps)]
    # decide-act: the grab closes in step 1 (holding, its target); step 2 reads it as done
    assert states == [("grabbing.closing", None),
                      ("grabbing.holding", "grabbing.closing_to_holding"),
                      ("carrying", "grabbing_to_carrying"), ("carrying", None)]


def test_cli_imports_a_folder_and_the_result_passes_fsc_check(tmp_path):
    out = tmp_path / "kicker"
    runner = CliRunner()
    imported = runner.invoke(cli, ["import", str(DATA / "kicker"), "-o", str(out)])
    assert imported.exit_code == 0, imported.output
    assert "13 of 13 transitions portable" in imported.output
    for design in ("kicker_root", "approach", "shoot"):
        checked = runner.invoke(cli, ["check", str(out / f"{design}.fsc")])
        assert checked.exit_code == 0, checked.output


def test_a_syntax_error_is_reported_at_its_line_without_a_traceback(tmp_path):
    bad = tmp_path / "bad.xabsl"
    bad.write_text("option bad\n{\n  initial state s\n  {\n"
                   "    decision { if (x) goto ; }\n  }\n}\n")
    result = CliRunner().invoke(cli, ["import", str(bad)])
    assert result.exit_code == 2
    assert f"{bad}:5:" in result.output and "Traceback" not in result.output


# -- a direct interpretation of the XABSL source, independent of the importer --------------

def _value(node, env, option_params):
    if not isinstance(node, Tree):
        raise AssertionError(node)
    kind, kids = node.data, node.children
    if kind == "number":
        return float(kids[0])
    if kind in ("true", "false"):
        return kind == "true"
    if kind == "name":
        return env[str(kids[0])]
    if kind == "param":
        return option_params[str(kids[0])]
    if kind == "unary":
        inner = _value(kids[1], env, option_params)
        return (not inner) if str(kids[0]) == "!" else -inner
    if kind == "call":
        args = [_value(a.children[1], env, option_params) for a in kids[1:]]
        return {"abs": abs, "min": min, "max": max}[str(kids[0])](*args)
    left, op, right = kids
    a = _value(left, env, option_params)
    if str(op) == "&&":
        return bool(a) and bool(_value(right, env, option_params))
    if str(op) == "||":
        return bool(a) or bool(_value(right, env, option_params))
    b = _value(right, env, option_params)
    return {"==": a == b, "!=": a != b, "<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b,
            "+": a + b, "-": a - b, "*": a * b, "/": a / b}[str(op)]


def _decide(node, env, params):
    """The target of a decision tree: a state name, None for stay, "" when it falls through."""
    if node.data == "goto":
        return str(node.children[0])
    if node.data == "stay":
        return None
    if node.data == "else_only":
        return _decide(node.children[0], env, params)
    if _value(node.children[0], env, params):
        return _decide(node.children[1], env, params)
    return _decide(node.children[2], env, params) if len(node.children) > 2 else ""


def _interpret(source: Path, inputs: list[dict], period: float) -> list[str]:
    option = next(i for i in parse_file(source).tree.children if i.data == "option")
    common = next((k.children[0] for k in option.children[1:]
                   if isinstance(k, Tree) and k.data == "common_decision"), None)
    states = {}
    current = None
    for s in option.children[1:]:
        if isinstance(s, Tree) and s.data == "state":
            name = str(next(k for k in s.children if not isinstance(k, Tree)))
            decision = next((k.children[0] for k in s.children
                             if isinstance(k, Tree) and k.data == "decision"), None)
            states[name] = decision
            if any(isinstance(k, Tree) and k.data == "state_mark" and
                   str(k.children[0]) == "initial" for k in s.children):
                current = name
    entered, trace, env = 0, [], {}
    for k, line in enumerate(inputs):
        env.update(line)
        env["state_time"] = (k * period - entered * period) * 1000
        target = _decide(common, env, {}) if common is not None else ""
        if target == "" and states[current] is not None:
            target = _decide(states[current], env, {})
        if target and target != current:
            current, entered = target, k
        trace.append(current)
    return trace


def _random_inputs(fields: dict[str, object], steps: int, seed: int) -> list[dict]:
    rng = random.Random(seed)
    lines = []
    for _ in range(steps):
        line = {}
        for name, kind in fields.items():
            if rng.random() < 0.3:
                line[name] = rng.random() < 0.5 if kind is bool else float(rng.randint(0, 10))
        lines.append(line)
    return lines


@pytest.mark.parametrize(("name", "fields"), [
    ("nested_tree", {"x": float, "y": float, "z": bool}),
    ("common_decision", {"alarm": bool, "level": float}),
])
@pytest.mark.parametrize("seed", range(4))
def test_imported_option_runs_like_its_decision_trees(name, fields, seed, tmp_path):
    source = DATA / "constructs" / f"{name}.xabsl"
    period = 0.125
    written = write_import(import_xabsl(source, period=period), tmp_path)
    opened = open_design(written[1])
    assert not [d for d in opened.diagnostics if d.is_error]
    inputs = _random_inputs(fields, 120, seed)
    defaults = {n: (False if kind is bool else 0.0) for n, kind in fields.items()}
    inputs[0] = {**defaults, **inputs[0]}
    expected = _interpret(source, inputs, period)
    robot = InputRobot.for_profile(opened.profile)
    engine = Engine(opened.machine, profile=opened.profile, robot=robot)
    got = []
    for line in inputs:
        robot.apply(line)
        got.append(engine.step_record().state)
    assert got == expected
    assert len(set(expected)) > 1  # the inputs move the option through its states
