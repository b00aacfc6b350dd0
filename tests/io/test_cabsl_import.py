"""CABSL import: every test file imports, every construct maps or is reported with its line,
the designs pass the checker against their generated profile, and imported options run in the
engine on recorded inputs with the trace a direct interpretation of their C++ transition code
gives."""

from __future__ import annotations

import json
import math
import operator
import random
import tomllib
from pathlib import Path

import pytest
from click.testing import CliRunner
from lark import Token

from fsc.app.design import open_design
from fsc.cli.main import cli
from fsc.io.cabsl import (
    _parser,
    import_cabsl,
    parse_file,
    read_options,
    read_statements,
    write_import,
)
from fsc.model import END_ABORTED, END_TARGET
from fsc.run.session import RunSession
from fsc.run.sources import RecordedSource

DATA = Path(__file__).parents[1] / "data" / "import" / "cabsl"
CONSTRUCTS = sorted((DATA / "constructs").glob("*.cpp"))
SOURCES = [DATA / "striker", DATA / "keeper", *CONSTRUCTS]


@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.name)
def test_every_test_file_imports_and_checks_against_its_profile(source, tmp_path):
    result = import_cabsl(source)
    assert not [d for d in result.diagnostics if d.is_error]
    written = write_import(result, tmp_path)
    assert written[0].name.endswith(".platform.toml")
    for path in written[1:]:
        opened = open_design(path)
        assert opened.profile is not None
        errors = [d.format() for d in opened.diagnostics if d.is_error]
        assert errors == [], errors
        design = opened.design or opened.machine
        assert design.order == "decide-act"
        places = {(s.x, s.y) for s in design.states}
        assert len(places) == len(design.states)


@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.name)
def test_every_construct_kept_as_raw_code_is_reported_once_with_its_line(source):
    result = import_cabsl(source)
    raw = [d for d in result.diagnostics if d.code == "raw-code"]
    assert len(raw) == sum(result.raw.values())
    assert all(d.line is not None and d.file for d in raw)
    # every statement of an action block became an action or stands in a note
    noted = sum(n.text.count("\n") for m in result.designs.values() for n in m.notes)
    assert result.actions + result.locals + noted >= result.statements


def test_states_of_every_kind_and_their_marks():
    machine = import_cabsl(DATA / "constructs" / "states.cpp").designs["WaitForSignal"]
    assert machine.initial == "waiting"
    assert [(s.id, s.end) for s in machine.states] == [
        ("waiting", None), ("acting", None), ("finished", END_TARGET), ("failed", END_ABORTED)]
    acting = machine.state("acting")
    assert [(t.target, t.cond) for t in acting.transitions] == [
        ("failed", "robot.signal.cancelled"), ("finished", "robot.signal.completed")]
    assert [a.id for a in acting.actions] == ["Wave"]


def test_decision_trees_become_ordered_guarded_transitions():
    machine = import_cabsl(DATA / "constructs" / "decision_tree.cpp").designs["ChooseSide"]
    centre = machine.state("centre")
    # goto centre inside centre stops the decision: later transitions exclude its path
    assert [(t.target, t.cond) for t in centre.transitions] == [
        ("left", "robot.ball.seen && (robot.ball.y > 500.0)"),
        ("right", "robot.ball.seen && (robot.ball.y < -500.0)"),
        ("searching", "!robot.ball.seen && (robot.ball.lostTime > 2000)"),
        ("left", "!robot.ball.seen && robot.team.forceLeft"),
    ]
    left = machine.state("left")
    assert [(t.target, t.cond) for t in left.transitions] == [
        ("searching", "!robot.ball.seen"),
        ("centre", "(robot.ball.y < 300.0) && !robot.team.forceLeft")]


def test_the_common_transition_comes_first_and_its_stops_hold_the_state():
    machine = import_cabsl(DATA / "constructs" / "common_transition.cpp").designs["FollowGame"]
    standing = machine.state("standing")
    # in standing, the common goto standing is a stop: the own transition excludes it
    assert [(t.target, t.cond) for t in standing.transitions] == [
        ("finished", "!(robot.gameState.penalty != 0) && robot.gameState.isFinished"),
        ("playing", "!(robot.gameState.penalty != 0) && robot.gameState.isPlaying"),
    ]
    playing = machine.state("playing")
    assert [t.target for t in playing.transitions] == ["standing", "finished", "standing"]
    profile = import_cabsl(DATA / "constructs" / "common_transition.cpp").profile_text
    assert 'gameState.isPlaying = { type = "bool", description = ' \
        '"theGameState.isPlaying()" }' in profile


def test_state_time_counts_seconds_and_option_time_stays_raw():
    result = import_cabsl(DATA / "constructs" / "state_time.cpp")
    machine = result.designs["TimedWave"]
    assert machine.state("raise_").transitions[0].cond == "state.time > 1.5"
    wave = machine.state("wave").transitions
    assert wave[0].cond == "((2 * 1000) <= (state.time * 1000)) && robot.hand.up" or \
        wave[0].cond == "(state.time * 1000 >= (2 * 1000)) && robot.hand.up" or \
        wave[0].cond == "((state.time * 1000) >= (2 * 1000)) && robot.hand.up"
    assert (wave[1].lang, wave[1].cond) == ("cabsl", "(option_time > 10000)")
    assert machine.state("lower").transitions[0].cond == "(state.time * 1000) != 0"
    assert result.raw == {"option_time": 1}


def test_option_parameters_become_constants_and_vars_stay_raw():
    result = import_cabsl(DATA / "constructs" / "parameters.cpp")
    machine = result.designs["ApproachTarget"]
    assert [(c.id, c.expr) for c in machine.constants] == [
        ("distance", "0.0"), ("slowly", "false"), ("nearDistance", "300.0"),
        ("patience", "2000")]
    walking = machine.state("walking")
    assert [(t.target, t.cond, t.lang) for t in walking.transitions] == [
        ("arrived", "distance < nearDistance", None),
        ("tired", "(state.time * 1000) > patience", None),
        ("tired", "(attempts > 3)", "cabsl"),
        ("arrived", "(target.translation.norm() < 10.f)", "cabsl")]
    walk = walking.actions[0]
    assert [(p.name, p.expr) for p in walk.params] == [("distance", "distance")]
    notes = {n.id: n.text for n in machine.notes}
    assert "WalkForward: .speed = slowly ? 0.3f : 1.f" in notes["walking_cabsl"]
    # what the design cannot hold stays in the option's note as written, for raw code
    assert notes["ApproachTarget_cabsl"].splitlines()[1:] == [
        "8: args((const Pose2f&) target)", "11: vars((int)(0) attempts)"]
    assert machine.state("arrived").actions[0].params[0].expr == "!slowly"
    assert result.raw == {"option variable (vars)": 1, "member of a local or argument": 1,
                          "conditional expression ?:": 1}


def test_action_blocks_become_actions_with_arguments_and_notes_for_the_rest():
    result = import_cabsl(DATA / "constructs" / "actions.cpp")
    machine = result.designs["Gesture"]
    pointing = machine.state("pointing")
    assert [(a.id, [(p.name, p.expr) for p in a.params]) for a in pointing.actions] == [
        ("PointAt", [("x", "(robot.arm.length * 0.9)"), ("y", "0.0"), ("fast", "true")]),
        ("set_motionRequest_speed", [("value", "0.5")]),
        ("set_motionRequest_motion", [("value", "MotionRequest_stand")]),
        ("LookForward", []),
        ("Say", []),
    ]
    text = machine.notes[0].text
    # a call with positional arguments of something not known as an option: C++ code
    for kept in ("if(theBall.seen) LookAtBall();", "for(int i = 0; i < 2; ++i) Blink();",
                 'Say: .text = "hello"', "Nod(2, 0.5f);"):
        assert kept in text
    assert "select_option" in machine.notes[1].text
    assert result.raw["select_option"] == 1
    profile = tomllib.loads(result.profile_text)
    assert profile["actions"]["set_motionRequest_motion"]["description"] == \
        "theMotionRequest.motion = value"
    assert profile["constants"]["MotionRequest_stand"]["description"] == "MotionRequest::stand"


def test_constructs_without_a_portable_meaning_are_kept_raw_at_their_line():
    result = import_cabsl(DATA / "constructs" / "raw_code.cpp")
    machine = result.designs["TrackObstacle"]
    watching = machine.state("watching")
    assert [(t.lang, t.cond) for t in watching.transitions] == [
        ("cabsl", "(theFrameInfo.getTimeSince(theObstacle.lastSeen) > 500)"),
        ("cabsl", "(near(400.f)) && ((startAngle = theOdometry.rotation), true)"),
        ("cabsl", "(theObstacles.list[0].distance < 200.f)")]
    lines = sorted(d.line for d in result.diagnostics if d.code == "raw-code")
    assert lines == [17, 19, 24, 26, 34, 36, 41]
    assert result.raw == {
        "method call with arguments": 1,
        "side effect in a transition": 1, "array index": 1, "statement in a transition": 1,
        "option variable (vars)": 2, "local of a C++ class type": 1}
    # the statement no goto follows is in a note; the output set before the states (in
    # every cycle) is the first action of every state
    texts = "\n".join(n.text for n in machine.notes)
    assert 'FAIL("unexpected");' in texts
    for state in machine.states:
        assert [(p.name, p.expr) for p in state.actions[0].params] == [
            ("value", "BehaviorStatus_tracking")]
        assert state.actions[0].id == "set_behaviorStatus_activity"


def test_enum_values_become_int_constants_and_enum_arguments_int_constants():
    result = import_cabsl(DATA / "constructs" / "enums.cpp")
    machine = result.designs["FollowRole"]
    assert [(c.id, c.expr) for c in machine.constants] == [("fallback", "0")]
    assert machine.state("defending").transitions[0].cond == \
        "robot.strategy.role == PositionRole_striker"
    profile = tomllib.loads(result.profile_text)
    assert profile["robot"]["strategy"]["role"]["type"] == "int"
    assert profile["constants"]["PositionRole_defender"]["value"] == 0
    assert profile["constants"]["PositionRole_striker"]["value"] == 1


def test_a_behaviour_folder_becomes_designs_with_includes_and_ends(tmp_path):
    result = import_cabsl(DATA / "striker")
    assert sorted(result.designs) == ["GoToBall", "Kick", "PlayStriker"]
    root = result.designs["PlayStriker"]
    go = root.state("goToBall")
    # the last option called in the action is the included design; action_done reads it
    assert go.src == "GoToBall.fsc" and [(p.name, p.expr) for p in go.overrides] == [
        ("speed", "0.8")]
    assert [a.id for a in go.actions] == ["LookAtBall"]
    assert [t.cond for t in go.transitions] == [
        "!robot.gameState.isPlaying", "robot.ballModel.timeSinceSeen > ballLostTime",
        "state.done"]
    kick = root.state("kick")
    profile = tomllib.loads(result.profile_text)
    assert kick.src == "Kick.fsc" and [(p.name, p.expr) for p in kick.overrides] == [
        ("kickType", str(profile["constants"]["KickInfo_forwardLong"]["value"]))]
    assert kick.transitions[-1].cond == "state.done || state.aborted"
    # a stateless option is an action; declarations give the defaults
    waiting = root.state("waiting")
    assert [(a.id, [(p.name, p.expr) for p in a.params]) for a in waiting.actions] == [
        ("LookForward", []), ("Stand", [("high", "true")])]
    profile = tomllib.loads(result.profile_text)
    assert profile["actions"]["Stand"]["params"]["high"] == {"type": "bool", "default": False}
    goto_ball = result.designs["GoToBall"]
    assert [(c.id, c.expr) for c in goto_ball.constants] == [
        ("speed", "1.0"), ("stopDistance", "200.0")]
    assert goto_ball.state("behindBall").end == END_TARGET
    written = write_import(result, tmp_path)
    opened = open_design(tmp_path / "PlayStriker.fsc")
    assert not [d for d in opened.diagnostics if d.is_error]
    assert {p.name for p in written} == {"striker.platform.toml", "GoToBall.fsc", "Kick.fsc",
                                         "PlayStriker.fsc"}


def test_cli_imports_a_folder_with_the_language_guessed_and_fsc_check_passes(tmp_path):
    out = tmp_path / "striker"
    runner = CliRunner()
    imported = runner.invoke(cli, ["import", str(DATA / "striker"), "-o", str(out)])
    assert imported.exit_code == 0, imported.output
    assert "3 designs and striker.platform.toml" in imported.output
    assert "14 of 14 transitions portable" in imported.output
    for design in ("PlayStriker", "GoToBall", "Kick"):
        checked = runner.invoke(cli, ["check", "--no-solver", str(out / f"{design}.fsc")])
        assert checked.exit_code == 0, checked.output
    one = runner.invoke(cli, ["import", str(DATA / "constructs" / "states.cpp"), "-o",
                              str(tmp_path / "states")])  # guessed from the content
    assert one.exit_code == 0, one.output
    assert (tmp_path / "states" / "WaitForSignal.fsc").is_file()
    named = runner.invoke(cli, ["import", str(DATA / "keeper"), "--from", "cabsl", "-o",
                                str(tmp_path / "keeper")])
    assert named.exit_code == 0, named.output
    assert sorted(p.name for p in (tmp_path / "keeper").iterdir()) == [
        "Dive.fsc", "GetUp.fsc", "Keeper.fsc", "keeper.platform.toml"]
    # declarations only: nothing to import, said so, nothing written
    empty = runner.invoke(cli, ["import", str(DATA / "striker" / "Skills" / "Skills.h"),
                                "-o", str(tmp_path / "none")])
    assert empty.exit_code == 2 and "no CABSL option with states" in empty.output
    assert not (tmp_path / "none").exists()


def test_a_syntax_error_is_reported_at_its_line_without_a_traceback(tmp_path):
    bad = DATA / "bad" / "unbalanced.cpp"
    result = CliRunner().invoke(cli, ["import", str(bad), "-o", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert f"{bad}:9:" in result.output and "CABSL syntax error" in result.output
    assert "Traceback" not in result.output and not (tmp_path / "out").exists()


# -- a direct interpretation of the CABSL source, independent of the importer ------------------

class _Run:
    """Runs one option's transition code on inputs, as CABSL's macros do: the common
    transition, then (when it did not jump) the state's own; a goto to another state enters
    it (state_time restarts), a goto to the state itself stops the decision."""

    def __init__(self, source: Path, option: str, profile: dict, period: float,
                 declarations: Path | None = None) -> None:
        f = parse_file(source)
        self.file = f
        self.option = next(o for o in read_options(f) if o.name == option)
        self.defaults = {}  # the declaration's defaults of the arguments, as read there
        if declarations is not None:
            d = parse_file(declarations)
            declared = next(o for o in read_options(d) if o.name == option)
            self.defaults = {x.name: (d, x.default) for x in declared.decls if x.default}
        body = read_statements(self.option.body)
        self.common = next((s for s in body if s.kind == "common"), None)
        self.states = {s.name: s for s in body if s.kind == "state"}
        self.initial = next(s.name for s in body if s.kind == "state"
                            and str(s.cond[0]) == "initial_state")
        self.period = period
        self.spelling = {}
        for key, spec in _leaves(profile["robot"]):
            self.spelling[spec["description"]] = key
        self.enums = {spec["description"]: spec["value"]
                      for spec in profile.get("constants", {}).values()}

    def text(self, pieces):
        return self.file.text[_pos(pieces[0], "start"):_pos(pieces[-1], "end")]

    def value(self, node, env):
        kind, kids = node.data, node.children
        if kind == "number":
            text = str(kids[0])
            factor = math.pi / 180 if text.endswith("_deg") else 1.0
            return float(text.removesuffix("_deg").rstrip("fF")) * factor
        if kind in ("true", "false"):
            return kind == "true"
        if kind == "name":
            name = "".join(str(t) for t in kids[0].children)
            if name in env:
                return env[name]
            return self.enums[name] if "::" in name else env["inputs"][self.spelling[name]]
        if kind in ("member", "call"):
            spelled = self.text_of(node)
            return env["inputs"][self.spelling[spelled]]
        if kind == "unary":
            inner = self.value(kids[1], env)
            return (not inner) if str(kids[0]) == "!" else -inner
        left, op, right = kids
        a = self.value(left, env)
        if str(op) == "&&":
            return bool(a) and bool(self.value(right, env))
        if str(op) == "||":
            return bool(a) or bool(self.value(right, env))
        return _OPS[str(op)](a, self.value(right, env))

    def text_of(self, node):
        if node.data == "name":
            return "".join(str(t) for t in node.children[0].children)
        if node.data == "member":
            return f"{self.text_of(node.children[0])}.{node.children[-1]}"
        return self.text_of(node.children[0]) + "()"

    def expr(self, pieces, env):
        return self.value(_parser().parse(self.text(pieces), start="expression").children[0],
                          env)

    def execute(self, stmts, env):
        """The goto reached (a state name) or None."""
        for stmt in stmts:
            if stmt.kind == "goto":
                return stmt.name
            if stmt.kind == "block":
                target = self.execute(stmt.body, env)
                if target is not None:
                    return target
            elif stmt.kind == "if":
                branch = stmt.then if self.expr(stmt.cond, env) else stmt.otherwise
                target = self.execute([branch], env) if branch is not None else None
                if target is not None:
                    return target
            elif stmt.kind == "simple":
                eq = next(k for k, p in enumerate(stmt.pieces) if str(p) == "=")
                env[str(stmt.pieces[eq - 1])] = self.expr(stmt.pieces[eq + 1:], env)
        return None

    def run(self, inputs: list[dict]) -> list[str]:
        constants = {}
        for d in self.option.decls:
            if d.name in self.defaults:
                file, pieces = self.defaults[d.name]
                text = file.text[_pos(pieces[0], "start"):_pos(pieces[-1], "end")]
                tree = _parser().parse(text, start="expression").children[0]
                constants[d.name] = self.value(tree, {"inputs": {}})
            elif d.default:
                constants[d.name] = self.expr(d.default, {"inputs": {}})
            else:
                constants[d.name] = False if d.type == "bool" else 0.0
        current, entered, trace, seen = self.initial, 0, [], {}
        for k, line in enumerate(inputs):
            seen.update(line)
            env = {**constants, "inputs": seen,
                   "state_time": round((k - entered) * self.period * 1000, 9)}
            target = self.execute(self.common.body, env) if self.common else None
            if target is None:
                own = next((b for b in self.states[current].body if b.kind == "transition"),
                           None)
                target = self.execute(own.body, env) if own else None
            if target is not None and target != current:
                current, entered = target, k
            trace.append(current)
        return trace


_OPS = {"==": operator.eq, "!=": operator.ne, "<": operator.lt, "<=": operator.le,
        ">": operator.gt, ">=": operator.ge, "+": operator.add, "-": operator.sub,
        "*": operator.mul, "/": operator.truediv}


def _pos(piece, which):
    if isinstance(piece, Token):
        return piece.start_pos if which == "start" else piece.end_pos
    return piece.meta.start_pos if which == "start" else piece.meta.end_pos


def _leaves(table: dict, prefix: str = ""):
    for key, value in table.items():
        if isinstance(value, dict) and "type" in value and not isinstance(value["type"], dict):
            yield prefix + key, value
        elif isinstance(value, dict):
            yield from _leaves(value, prefix + key + ".")


def _random_inputs(fields: dict[str, str], steps: int, seed: int) -> list[dict]:
    rng = random.Random(seed)
    lines = []
    for k in range(steps):
        line = {}
        for name, kind in fields.items():
            if k == 0 or rng.random() < 0.3:
                line[name] = (rng.random() < 0.5 if kind == "bool" else
                              rng.randint(0, 2) if kind == "int" else
                              0.0 if rng.random() < 0.3 else float(rng.randrange(-1000, 3000, 50)))
        lines.append(line)
    return lines


@pytest.mark.parametrize(("source", "option"), [
    ("constructs/decision_tree.cpp", "ChooseSide"),
    ("constructs/common_transition.cpp", "FollowGame"),
    ("constructs/enums.cpp", "FollowRole"),
    ("striker", "GoToBall"),
])
@pytest.mark.parametrize("seed", range(3))
def test_imported_option_runs_like_its_transition_code(source, option, seed, tmp_path):
    period = 0.25
    result = import_cabsl(DATA / source, period=period)
    assert result.portable_transitions == result.transitions or source == "striker"
    written = write_import(result, tmp_path)
    opened = open_design(tmp_path / f"{option}.fsc")
    assert not [d for d in opened.diagnostics if d.is_error]
    profile = tomllib.loads(written[0].read_text())
    fields = {key: spec["type"] for key, spec in _leaves(profile["robot"])}
    inputs = _random_inputs(fields, 120, seed)
    if source.endswith(".cpp"):
        run = _Run(DATA / source, option, profile, period)
    else:
        run = _Run(DATA / source / "Skills" / f"{option}.cpp", option, profile, period,
                   declarations=DATA / source / "Skills" / "Skills.h")
    expected = run.run(inputs)
    recorded = tmp_path / "inputs.jsonl"  # the recording the engine replays
    recorded.write_text("".join(json.dumps(line) + "\n" for line in inputs))
    session = RunSession(opened.machine, opened.profile, RecordedSource(recorded))
    got = [record.state for record in session.run()]
    assert got == expected
    assert len(set(expected)) > 1  # the inputs move the option through its states


def test_nesting_too_deep_for_the_reader_is_an_error_at_its_place_never_a_crash(tmp_path):
    deep = tmp_path / "deep.cpp"
    deep.write_text("option(A)\n{\n  initial_state(s)\n  {\n    transition\n    {\n"
                    + "{" * 500 + "goto s;" + "}" * 500 + "\n    }\n  }\n}\n")
    result = CliRunner().invoke(cli, ["import", str(deep), "-o", str(tmp_path / "out")])
    assert result.exit_code == 2 and f"{deep}:7:" in result.output
    assert "nested deeper than 100" in result.output and "Traceback" not in result.output
    chained = tmp_path / "chained.cpp"
    chained.write_text("option(B)\n{\n  initial_state(s)\n  {\n    transition\n    {\n"
                       "      " + "if(theX.on) " * 500 + "goto t;\n    }\n  }\n"
                       "  state(t) {}\n}\n")
    result = import_cabsl(chained)
    assert [d.line for d in result.diagnostics if d.is_error] == [7, None]
    long = tmp_path / "long.cpp"
    long.write_text("option(C)\n{\n  initial_state(s)\n  {\n    transition\n    {\n"
                    "      if(" + " + ".join(["theX.v"] * 500) + " > 1.f)\n        goto t;\n"
                    "    }\n  }\n  state(t) {}\n}\n")
    result = import_cabsl(long)
    assert result.raw == {"expression nested too deeply": 1}
    assert open_design(write_import(result, tmp_path / "c")[1]).ok


def test_a_statement_of_the_common_transition_no_goto_follows_is_noted_once(tmp_path):
    source = tmp_path / "common.cpp"
    source.write_text("option(C)\n{\n  common_transition\n  {\n    if(theX.a)\n      goto s;\n"
                      '    FAIL("no state");\n  }\n  initial_state(s)\n  {\n    transition\n'
                      "    {\n      if(theX.b)\n        goto t;\n    }\n  }\n  state(t) {}\n}\n")
    result = import_cabsl(source)
    assert [(d.line, d.code) for d in result.diagnostics] == [(7, "raw-code")]
    machine = result.designs["C"]
    assert [n.text for n in machine.notes] == [
        'CABSL code not mapped (common_transition):\n7: FAIL("no state");']
    assert [t.cond for t in machine.state("s").transitions] == ["!robot.x.a && robot.x.b"]


def test_a_behaviour_with_includes_runs_and_action_done_reads_the_included_target(tmp_path):
    write_import(import_cabsl(DATA / "striker"), tmp_path)
    opened = open_design(tmp_path / "PlayStriker.fsc")
    assert opened.ok
    lines = [{"gameState.isPlaying": True, "ballModel.seen": False,
              "ballModel.distance": 1000.0, "ballModel.timeSinceSeen": 0.0},
             {"ballModel.seen": True}, {}, {"ballModel.distance": 150.0}, {}, {}]
    recorded = tmp_path / "inputs.jsonl"
    recorded.write_text("".join(json.dumps(line) + "\n" for line in lines))
    records = RunSession(opened.machine, opened.profile, RecordedSource(recorded)).run()
    # GoToBall reaches its target state behindBall; the next step PlayStriker's action_done
    # (state.done of goToBall) takes it on to kick. CABSL would also run Kick's first
    # decision in that cycle; a design takes one transition per step: a step later
    assert [(r.state, r.transition) for r in records] == [
        ("searchForBall", "waiting_to_searchForBall"),
        ("goToBall.walking", "searchForBall_to_goToBall"),
        ("goToBall.walking", None),
        ("goToBall.behindBall", "goToBall.walking_to_behindBall"),
        ("kick.aligning", "goToBall_to_kick"),
        ("kick.kicking", "kick.aligning_to_kicking")]
    assert records[3].actions == ("LookAtBall", "Stand")
