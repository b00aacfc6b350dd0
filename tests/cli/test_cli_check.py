"""`fsc check`: SPEC section 7's output format and exit codes, on good, bad and hostile files."""

import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from fsc.cli.main import cli
from helpers.bad_designs import CASES

DATA = Path(__file__).parent.parent / "data"
FIGURE3 = DATA / "figure3.fsc"


def run(*args):
    return CliRunner().invoke(cli, ["check", *map(str, args)])


def test_figure3_prints_the_three_warnings_and_exits_0():
    result = run(FIGURE3)
    assert result.exit_code == 0
    lines = result.output.splitlines()
    assert not any(": error: " in line for line in lines)
    # The condition rules add notes and warnings about the legacy conditions; these are the
    # structural rules', in this order among them.
    assert [line for line in lines if "legacy" not in line and "constant" not in line] == [
        f"{FIGURE3}:4:5: warning: transition 'BallKnownT' of state 'SearchBallState' has no "
        "target: taken, it leaves the state unchanged and later transitions are not tried",
        f"{FIGURE3}:7:3: warning: state 'KickState' is unreachable: no sequence of transitions "
        "leads to it from the initial state 'SearchBallState'",
        f"{FIGURE3}:12:3: warning: state 'GoToBallState' is unreachable: no sequence of "
        "transitions leads to it from the initial state 'SearchBallState'",
        f"{FIGURE3}:13:74: warning: repaired a bare '<' inside an attribute value (not "
        "well-formed XML); it is read as '&lt;'",
    ]


def test_clean_file_prints_nothing():
    # flat.fsc is clean for the structural checks; the solver notes two guards that can be
    # true at once (tests/analysis), so --no-solver here
    result = run(DATA / "flat.fsc", "--no-solver")
    assert (result.exit_code, result.output) == (0, "")
    clean = Path(__file__).parent.parent.parent / "examples" / "striker.fsc"
    assert (run(clean).exit_code, run(clean).output) == (0, "")


def test_errors_in_the_design_exit_1(tmp_path):
    path = tmp_path / "bad.fsc"
    path.write_text('<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0">\n'
                    '  <state id="A"><transition id="T" target="B"/></state>\n</scxml>\n')
    result = run(path)
    assert result.exit_code == 1
    assert result.output == (f"{path}:2:44: error: transition 'T' targets 'B', which is not "
                             "a state\n")


@pytest.mark.parametrize("name", sorted(n for n, case in CASES.items() if case[2] is not None))
def test_unusable_input_exits_2_with_a_located_message(tmp_path, name):
    data, line, words = CASES[name]
    path = tmp_path / f"{name}.fsc"
    path.write_bytes(data)
    result = run(path)
    assert result.exit_code == 2
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert result.output.startswith(f"{path}:{line}:")
    assert ": error: " in result.output and words in result.output
    assert "Traceback" not in result.output


def test_missing_file_and_folder_exit_2(tmp_path):
    result = run(tmp_path / "nope.fsc")
    assert result.exit_code == 2
    assert result.output == f"{tmp_path / 'nope.fsc'}: error: cannot read: No such file or " \
        "directory\n"
    assert run(tmp_path).exit_code == 2


def test_worst_exit_code_of_several_files_wins(tmp_path):
    broken = tmp_path / "broken.fsc"
    broken.write_bytes(b"<scxml")
    result = run(FIGURE3, broken, DATA / "flat.fsc")
    assert result.exit_code == 2
    assert sum(line.startswith(str(FIGURE3)) for line in result.output.splitlines()) >= 4
    assert f"{broken}:1:" in result.output


def test_quiet_shows_errors_only(tmp_path):
    result = run("--quiet", FIGURE3)
    assert (result.exit_code, result.output) == (0, "")


def test_colour_on_request_keeps_the_text():
    result = CliRunner().invoke(cli, ["check", "--color", str(FIGURE3)])
    assert result.exit_code == 0
    assert "\x1b[" in result.output
    assert "warning:" in result.output and "GoToBallState" in result.output


def test_installed_command_runs_without_a_traceback(tmp_path):
    bomb = tmp_path / "bomb.fsc"
    bomb.write_bytes(CASES["entity-bomb"][0])
    proc = subprocess.run([sys.executable, "-m", "fsc.cli.main", "check", str(bomb), str(FIGURE3)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr == ""
    assert "DOCTYPE declarations are not allowed" in proc.stdout
