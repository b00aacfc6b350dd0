"""`fsc check` with the guard analysis: the findings as lines, --no-solver, --format json."""

import json

from click.testing import CliRunner

from fsc.cli.main import cli

DESIGN = """\
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A">
  <state id="A">
    <transition id="Low" cond="robot.x &lt;= 1" target="B"/>
    <transition id="High" cond="robot.x &gt; 1" target="A"/>
    <transition id="Seen" cond="robot.seen" target="C"/>
    <transition id="Never" cond="robot.x &gt; 2 &amp;&amp; robot.x &lt; 1" target="A"/>
  </state>
  <state id="B">
    <transition id="Near" cond="robot.x &lt; 0.5" target="A"/>
    <transition id="Flag" cond="robot.seen" target="A"/>
  </state>
  <state id="C"/>
</scxml>
"""


def run(*args):
    return CliRunner().invoke(cli, ["check", *map(str, args)])


def test_findings_are_lines_with_codes_in_file_order(tmp_path):
    path = tmp_path / "d.fsc"
    path.write_text(DESIGN)
    result = run(path)
    assert result.exit_code == 0
    lines = result.output.splitlines()
    assert lines[:2] == [
        f"{path}:5:5: warning: transition 'Seen' of state 'A' can never fire: whenever it is "
        "true, one of the earlier transitions 'Low', 'High' is taken first",
        f"{path}:6:5: warning: transition 'Never' of state 'A' can never fire: its condition is "
        "never true",
    ]
    assert lines[2].startswith(f"{path}:10:5: note: transitions 'Near' and 'Flag' are both true "
                               "when robot.seen = true, robot.x = ")
    assert lines[3] == (f"{path}:12:3: warning: state 'C' is unreachable: every way to it from "
                        "the initial state 'A' goes through a transition that can never fire: "
                        "'Seen' (shadowed)")
    assert len(lines) == 4


def test_no_solver_keeps_the_structural_checks(tmp_path):
    path = tmp_path / "d.fsc"
    path.write_text(DESIGN)
    result = run(path, "--no-solver")
    assert (result.exit_code, result.output) == (0, "")


def test_json_for_tools(tmp_path):
    path = tmp_path / "d.fsc"
    path.write_text(DESIGN)
    result = run(path, "--format", "json")
    assert result.exit_code == 0
    data = json.loads(result.output)
    assert data["exit"] == 0
    assert data["summary"] == {"error": 0, "warning": 3, "note": 1}
    by_code = {d["code"]: d for d in data["diagnostics"]}
    assert by_code["shadowed-transition"]["related"] == ["Low", "High"]
    assert by_code["shadowed-transition"]["element"] == "Seen"
    assert (by_code["dead-transition"]["line"], by_code["dead-transition"]["column"]) == (6, 5)
    witness = by_code["overlapping-transitions"]["witness"]
    assert witness["robot.seen"] is True and witness["robot.x"] < 0.5
    assert by_code["overlapping-transitions"]["related"] == ["Near"]


def test_json_of_unusable_input_exits_2(tmp_path):
    path = tmp_path / "bad.fsc"
    path.write_text("not xml")
    result = run(path, "--format", "json")
    assert result.exit_code == 2
    data = json.loads(result.output)
    assert [d["code"] for d in data["diagnostics"]] == ["unusable-input"]


def test_solver_timeout_makes_hard_queries_unknown(tmp_path):
    # Fermat's last theorem for cubes: nonlinear integer arithmetic, beyond any solver
    (tmp_path / "ints.platform.toml").write_text(
        'name = "ints"\n[robot]\na = "int"\nb = "int"\nc = "int"\n')
    path = tmp_path / "hard.fsc"
    cond = ("robot.a &gt; 0 &amp;&amp; robot.b &gt; 0 &amp;&amp; robot.c &gt; 0 &amp;&amp; "
            "robot.a * robot.a * robot.a + robot.b * robot.b * robot.b == "
            "robot.c * robot.c * robot.c")
    path.write_text(
        '<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" '
        'platform="ints.platform.toml">\n'
        f'  <state id="A">\n    <transition id="Hard" cond="{cond}" target="A"/>\n'
        '  </state>\n</scxml>\n')
    result = run(path, "--solver-timeout", "20")
    assert (result.exit_code, result.output) == (0, (
        f"{path}:3:5: note: transition 'Hard' of state 'A': the solver ran out of time; "
        "nothing is claimed about whether it can fire\n"))
