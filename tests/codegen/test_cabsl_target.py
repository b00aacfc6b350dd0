"""The ``cabsl`` target: a design written back as a CABSL option (B-Human's behaviour macros),
from the design as written: state macros for initial, target and aborted states, transitions
in priority order as ``if(...) goto``, actions as calls with designated arguments, an include
as a call of the included option with its overrides, ``state.time`` as ``state_time`` in ms,
``state.done`` as ``action_done``; what CABSL cannot say refused at its element; every
generated option compiles (g++ -fsyntax-only, tests/codegen/cabsl_check.py)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from cabsl_check import STRIKER_FIELDS, STRIKER_STUBS, syntax_check  # tests/codegen on the path
from click.testing import CliRunner

from fsc.app.codegen import generate, prepare
from fsc.cli.main import cli
from fsc.codegen import CodegenError
from fsc.codegen import generate as generate_code
from fsc.io.fsc_format import read_fsc_bytes
from fsc.model import Action, Param

DATA = Path(__file__).parents[1] / "data" / "codegen" / "cabsl"
needs_gxx = pytest.mark.skipif(shutil.which("g++") is None, reason="needs g++")


def option_text(design: Path, tmp_path: Path) -> str:
    result = generate(prepare(design, "cabsl", tmp_path / design.stem))
    [path] = result.files
    return path.read_text(encoding="utf-8")


def test_a_design_becomes_an_option_with_its_structure(tmp_path):
    text = option_text(DATA / "striker.fsc", tmp_path)
    assert text.startswith("// generated from striker.fsc by fsc — do not edit\n")
    assert "option(Striker,\n       args((float)(0.4f) near,\n            (int)(12) patience))" \
        in text
    assert """  initial_state(Search)
  {
    transition
    {
      if(ball.seen && ball.distance < near)
        goto Shoot;
      if(state_time >= 20000)
        goto Lost;
    }
    action
    {
      Turn({.speed = std::min<float>(ball.distance, 1) / 2});
    }
  }""" in text
    # the include: its own actions first, then the included design's option, last called
    assert """    transition
    {
      if(action_done)
        goto Cheer;
      if(action_aborted || (!ball.seen && state_time > 1500))
        goto Search;
    }
    action
    {
      LookAt({.x = ball.x, .y = -ball.y});
      KickBall({.power = 3});
    }""" in text
    assert "  target_state(Cheer)\n" in text and "  aborted_state(Lost)\n" in text
    assert text.index("Search)") < text.index("Shoot)") < text.index("Cheer)") < \
        text.index("Lost)")


def test_the_fsc_generate_command_writes_the_option(tmp_path):
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["generate", str(DATA / "kick.fsc"), "--target", "cabsl",
                                      "-o", str(out)])
    assert result.exit_code == 0, result.output
    text = (out / "KickBall.h").read_text(encoding="utf-8")
    assert "if(state_time > power * 0.5f * 1000)" not in text  # not a literal: divided
    assert "if((state_time / 1000.f) > power * 0.5f)" in text
    assert "  target_state(Done) {}\n" in text and "  aborted_state(Failed) {}\n" in text


DESIGN = """<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" name="Bad">
  <state id="A" x="1" y="1">
    <transition id="T" event="" cond="COND" TARGET/>
  </state>
  <state id="B" x="1" y="1">CHILD</state>
</scxml>
"""


@pytest.mark.parametrize(("cond", "target", "child", "message"), [
    ("state.steps > 3", 'target="B"', "", "state.steps has no CABSL equivalent"),
    ("robot.x", "", "", "has no target"),
    ("robot.x", 'target="B"', '<state id="C" x="1" y="1"/>', "a composite state cannot"),
])
def test_what_cabsl_cannot_say_is_refused_at_its_element(cond, target, child, message,
                                                          tmp_path):
    text = DESIGN.replace("COND", cond).replace("TARGET", target).replace("CHILD", child)
    machine = read_fsc_bytes(text.encode()).machine
    with pytest.raises(CodegenError, match=message) as caught:
        generate_code(machine, "cabsl", tmp_path)
    assert caught.value.diagnostics[0].line is not None
    assert not any(tmp_path.iterdir())  # nothing written


def test_names_that_are_not_identifiers_cannot_reach_the_option(tmp_path):
    machine = read_fsc_bytes(DESIGN.replace("COND", "robot.x").replace("TARGET", 'target="B"')
                             .replace("CHILD", "").encode()).machine
    machine.states[1].actions.append(Action("Kick(); system"))
    with pytest.raises(CodegenError, match="action 'Kick\\(\\); system' is not an identifier"):
        generate_code(machine, "cabsl", tmp_path)
    machine.states[1].actions[0] = Action("Kick", params=[Param("x = 1, .y", "1")])
    with pytest.raises(CodegenError, match="parameter 'x = 1, .y' is not an identifier"):
        generate_code(machine, "cabsl", tmp_path)
    assert not any(tmp_path.iterdir())


def test_raw_cabsl_conditions_pass_through_and_other_languages_are_refused(tmp_path):
    text = DESIGN.replace('cond="COND"', 'cond="(theBall.timeSince(3) &lt; 100)" lang="cabsl"')
    machine = read_fsc_bytes(text.replace("TARGET", 'target="B"').replace("CHILD", "")
                             .encode()).machine
    generate_code(machine, "cabsl", tmp_path)
    assert "      if(theBall.timeSince(3) < 100)\n        goto B;" in \
        (tmp_path / "Bad.h").read_text(encoding="utf-8")
    machine.states[0].transitions[0].lang = "cpp"
    with pytest.raises(CodegenError, match='only lang="cabsl" code'):
        generate_code(machine, "cabsl", tmp_path / "again")


@needs_gxx
def test_the_generated_options_compile_as_members_of_one_behaviour(tmp_path):
    options = {}
    for design in ("striker.fsc", "kick.fsc"):
        result = generate(prepare(DATA / design, "cabsl", tmp_path / design))
        [path] = result.files
        options[path.stem] = path.read_text(encoding="utf-8")
    fields = STRIKER_FIELDS
    stubs = STRIKER_STUBS  # the actions the designs run, declared as options of the framework
    options = {"stubs": stubs, **options}
    compiled = syntax_check(options, None, tmp_path, fields)
    assert compiled.returncode == 0, compiled.stderr
    # and a wrong goto is a compiler error: the check is a real one
    options["KickBall"] = options["KickBall"].replace("goto Done;", "goto Nowhere;")
    broken = syntax_check(options, None, tmp_path, fields)
    assert broken.returncode != 0 and "Nowhere" in broken.stderr


def test_an_output_the_profile_describes_is_assigned(tmp_path):
    from fsc.io.cabsl import import_cabsl, write_import

    written = write_import(import_cabsl(Path(__file__).parents[1] / "data" / "import" / "cabsl"
                                        / "constructs" / "actions.cpp"), tmp_path / "fsc")
    text = option_text(written[1], tmp_path)
    assert "      theMotionRequest.speed = 0.5f;\n" in text
    assert "      theMotionRequest.motion = MotionRequest::stand;\n" in text
    assert "      PointAt({.x = theArm.length * 0.9f, .y = 0.f, .fast = true});\n" in text
    # the import could not map an argument: the line says so instead of writing a call
    assert "    // 16: if(theBall.seen) LookAtBall();\n" in text
