"""Push-button build: streaming output, timeout, cancel, and compiler errors mapped back to the
``.fsc`` line and the transition or state id."""

from __future__ import annotations

import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from fsc.cli.build import command as build_command
from fsc.codegen import Build, map_compiler_output
from fsc.io.fsc_format import read_fsc

TYPO = """<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" name="Typo"
       platform="soccer">
  <state id="A" x="0" y="0">
    <transition id="FineT" event="" cond="robot.fallen" target="B"/>
    <transition id="TypoT" event="" cond="robot.balknown || robot.fallen" lang="cpp" target="B"/>
    <action id="Kick"/>
  </state>
  <state id="B" x="0" y="0">
    <transition id="BackT" event="" target="A"/>
  </state>
</scxml>
"""


def _line_of(text: str) -> tuple[int, str]:
    return next((i, line) for i, line in enumerate(TYPO.splitlines(), 1) if text in line)


def run_cli(*args: str):
    return CliRunner().invoke(build_command, list(args), catch_exceptions=False)


def test_raw_cpp_typo_fails_and_names_fsc_line_and_transition(tmp_path):
    design = tmp_path / "typo.fsc"
    design.write_text(TYPO, encoding="utf-8")
    result = run_cli(str(design), "-o", str(tmp_path / "out"))
    assert result.exit_code == 1
    number, line = _line_of("TypoT")
    column = line.index("balknown") + 1  # gcc's column is the .fsc column of the typo
    expected = f"{design}:{number}:{column}: error: in transition TypoT:"
    assert expected in result.output
    assert "balknown" in result.output and "build failed" in result.output


def test_fixed_typo_builds_and_runs(tmp_path):
    design = tmp_path / "typo.fsc"
    design.write_text(TYPO.replace("balknown", "ballknown"), encoding="utf-8")
    result = run_cli(str(design), "-o", str(tmp_path / "out"))
    assert result.exit_code == 0, result.output
    assert "build succeeded" in result.output
    program = tmp_path / "out" / "typo"
    done = subprocess.run([str(program), "--steps", "2"], input='{"fallen": true}\n',
                          capture_output=True, text=True, check=True)
    assert '"transition": "FineT"' in done.stdout.splitlines()[0]


def test_missing_action_implementation_maps_to_the_state(tmp_path):
    """Generation gap: actions.cpp is created once; an action added to the design later has
    no implementation there, and the link error names the state that uses it."""
    design = tmp_path / "d.fsc"
    design.write_text(TYPO.replace("balknown", "ballknown"), encoding="utf-8")
    out = tmp_path / "out"
    assert run_cli(str(design), "-o", str(out)).exit_code == 0
    (out / "actions.cpp").write_text('#include "soccer_actions.hpp"\n'
                                     "namespace typo_fsc::actions {\n"
                                     "void Stand(Robot&) {}\n}\n", encoding="utf-8")
    result = run_cli(str(design), "-o", str(out))
    assert result.exit_code == 1
    kick_line = _line_of("Kick")[0]
    assert f"{design}:{kick_line}" in result.output
    assert "in state A: action Kick has no implementation" in result.output


def test_build_streams_lines_as_they_come(tmp_path):
    script = "import time\nfor i in range(3):\n    print('line', i, flush=True)\n" \
             "    time.sleep(0.3)\n"
    build = Build([sys.executable, "-c", script], tmp_path, timeout=30)
    seen = []
    for line in build.lines():
        seen.append((line, time.monotonic()))
    assert [s for s, _ in seen] == ["line 0", "line 1", "line 2"]
    assert seen[2][1] - seen[0][1] > 0.4  # the first line arrived before the last was printed
    assert build.result.ok and build.result.returncode == 0


def test_build_timeout_stops_the_command(tmp_path):
    start = time.monotonic()
    result = Build("echo started; sleep 30", tmp_path, timeout=0.5).wait()
    assert result.status == "timeout" and not result.ok
    assert result.output[0] == "started"
    assert time.monotonic() - start < 10


def test_build_cancel_from_another_thread(tmp_path):
    build = Build("echo go; sleep 30; echo never", tmp_path, timeout=60)
    lines = iter(build.lines())
    assert next(lines) == "go"
    threading.Timer(0.2, build.cancel).start()
    rest = list(lines)
    assert "never" not in rest
    assert build.result.status == "cancelled"


def test_build_that_cannot_start(tmp_path):
    result = Build([str(tmp_path / "no-such-make")], tmp_path).wait()
    assert result.status == "error" and "cannot run" in result.output[0]


def test_failed_command_status(tmp_path):
    build = Build("echo oops >&2; exit 3", tmp_path)
    result = build.wait()
    assert result.status == "failed" and result.returncode == 3 and result.output == ["oops"]
    assert build.wait() is result and list(build.lines()) == []  # asking again is harmless


def test_map_compiler_output_design_and_generated_files(tmp_path):
    design = tmp_path / "typo.fsc"
    design.write_text(TYPO, encoding="utf-8")
    machine = read_fsc(design).machine
    out = tmp_path / "gen"
    out.mkdir()
    lines = [
        "../typo.fsc:6:49: error: no member named 'balknown'",
        "../typo.fsc:7:5: error: 'Kick' is not a member",
        "controller.hpp:12:3: warning: something in generated code",
        "make: *** [Makefile:8: typo] Error 1",
    ]
    found = map_compiler_output(lines, cwd=out, design_path=design, machine=machine)
    assert [(d.line, d.element, d.severity.value) for d in found] == [
        (6, "TypoT", "error"), (7, "A", "error"), (12, None, "warning")]
    assert found[0].format().startswith(f"{design}:6:49: error: in transition TypoT:")
    assert found[2].file == str((out / "controller.hpp").resolve())
    # a build that runs in another folder (the profile's build folder) still maps
    elsewhere = tmp_path / "build"
    elsewhere.mkdir()
    again = map_compiler_output(lines[:1], cwd=elsewhere, design_path=design, machine=machine,
                                generated=out)
    assert again[0].element == "TypoT"


@pytest.mark.skipif(shutil.which("make") is None, reason="needs make")
def test_python_target_build_byte_compiles(tmp_path):
    design = tmp_path / "d.fsc"
    design.write_text(TYPO.replace("balknown", "ballknown").replace(' lang="cpp"', ""),
                      encoding="utf-8")
    result = run_cli(str(design), "--target", "python", "-o", str(tmp_path / "py"))
    assert result.exit_code == 0, result.output
    assert "py_compile" in result.output
    assert Path(tmp_path / "py" / "typo_controller.py").is_file()


def test_profile_names_target_folder_output_and_build_command(tmp_path):
    """A user profile beside the design: its template folder (relative to the profile), its
    output folder (relative to the design) and its build command."""
    from test_generate import _user_target

    _user_target(tmp_path / "mytemplates", "{{ program }}.txt")
    (tmp_path / "robot.platform.toml").write_text(
        'name = "mine"\n[robot]\nballknown = { type = "bool" }\nfallen = { type = "bool" }\n'
        '[actions]\nKick = "kick"\n[codegen]\ntarget = "mytemplates"\noutput = "out"\n'
        '[build]\ncommand = "echo built-by-profile && ls"\n', encoding="utf-8")
    design = tmp_path / "typo.fsc"
    text = TYPO.replace("balknown", "ballknown").replace(' lang="cpp"', "")
    design.write_text(text.replace('platform="soccer"', 'platform="robot.platform.toml"'),
                      encoding="utf-8")
    result = run_cli(str(design))
    assert result.exit_code == 0, result.output
    assert "built-by-profile" in result.output and "typo.txt" in result.output
    assert (tmp_path / "out" / "typo.txt").read_text().startswith("# generated from typo.fsc")


def test_raw_cpp_statements_like_the_papers_figure(tmp_path):
    """Raw C++ may be the paper's statement form (`if (...) return true;`): it is pasted as
    the condition's body, which returns false when it falls through."""
    design = tmp_path / "typo.fsc"
    design.write_text(TYPO.replace('cond="robot.balknown || robot.fallen"',
                                   'cond="if (robot.ballknown) { return !robot.fallen; }"'),
                      encoding="utf-8")
    out = tmp_path / "out"
    assert run_cli(str(design), "-o", str(out)).exit_code == 0
    inputs = '{"ballknown": false}\n{"ballknown": true}\n{}\n{"fallen": true}\n'
    done = subprocess.run([str(out / "typo")], input=inputs, capture_output=True, text=True,
                          check=True)
    taken = [line.split('"transition": ')[1].rstrip("}") for line in done.stdout.splitlines()]
    assert taken == ["null", '"TypoT"', '"BackT"', '"FineT"']
