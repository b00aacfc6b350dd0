"""The condition, action and constant rules inside `fsc.checker` and `fsc check`: the paper's
figure is clean on `soccer`, and each diagnostic lands on the exact line and column."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from fsc.checker import check
from fsc.cli.check import command as check_command
from fsc.io.fsc_format import read_fsc, read_fsc_bytes
from fsc.platform import load_profile

DATA = Path(__file__).parent.parent / "data"
SHARED = Path(__file__).parents[3] / "shared"
SOCCER = load_profile("soccer")


def condition_codes(found):
    mine = {"condition-syntax", "unknown-name", "type-mismatch", "not-bool", "arity",
            "unknown-function", "unknown-action", "legacy-condition", "raw-condition",
            "constant-type", "underscore-name", "literal-range"}
    return [(d.code, d.element, d.severity.value) for d in found if d.code in mine]


def design(body: str, platform: str = "soccer", name: str = "d.fsc"):
    text = ('<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" '
            f'platform="{platform}">\n{body}</scxml>\n')
    return text, read_fsc_bytes(text.encode(), file=name).machine


def test_paper_figure_has_no_condition_errors_on_soccer():
    found = check(read_fsc(DATA / "figure3.fsc").machine, profile=SOCCER, file="figure3.fsc")
    assert not [d for d in found if d.is_error]
    assert condition_codes(found) == [
        ("legacy-condition", "BallKnownT", "note"),
        ("legacy-condition", "BallUnknownT", "note"),
        ("legacy-condition", "CloseEnoughT", "note"),
    ]


def test_paper_text_figure_as_printed(tmp_path):
    # Figure 3 cut from the seed paper itself, when the paper is at hand.
    paper = SHARED / "000_099c130abde02726.txt"
    if not paper.exists():
        return
    text = paper.read_text("utf-8")
    start = text.index('<?xml version="1.0"')
    figure = text[start:text.index("</scxml>", start) + len("</scxml>")]
    machine = read_fsc_bytes(figure.encode(), file="fig3.fsc").machine
    found = check(machine, profile=SOCCER)
    assert not [d for d in found if d.is_error]


def test_condition_errors_at_line_and_column_inside_the_attribute():
    text, machine = design(
        '  <state id="A" x="0" y="0">\n'
        '    <transition id="T" target="A" cond="robot.ballknown &amp;&amp;\n'
        '        robot.ball.distanse &lt; threshold"/>\n'
        '    <action id="Kik"/>\n'
        '  </state>\n')
    found = check(machine, profile=SOCCER, file="d.fsc")
    by_code = {d.code: d for d in found}
    cond = by_code["unknown-name"]
    assert (cond.line, cond.column) == (5, 9)  # robot.ball.distanse on the next line
    assert cond.format().startswith("d.fsc:5:9: error: transition 'T' of state 'A': "
                                    "unknown robot field 'robot.ball.distanse'")
    assert "did you mean 'robot.ball.distance'?" in cond.message
    action = by_code["unknown-action"]
    assert (action.line, action.element) == (6, "A")
    assert "did you mean 'Kick'?" in action.message


def test_offsets_count_entity_references_as_one_character():
    text, machine = design('  <state id="A">\n'
                           '    <transition id="T" cond="1 &lt; 2 &amp;&amp; robot.nope"/>\n'
                           '  </state>\n')
    (d,) = [d for d in check(machine, profile=SOCCER) if d.code == "unknown-name"]
    line = text.splitlines()[d.line - 1]
    assert line[d.column - 1:].startswith("robot.nope")


def test_without_platform_actions_and_fields_are_not_checked():
    _, machine = design('  <state id="A">\n    <transition id="T" target="A" '
                        'cond="robot.whatever &gt; 3"/>\n    <action id="Anything"/>\n'
                        '  </state>\n')
    machine.platform = None
    assert condition_codes(check(machine)) == []


def test_raw_code_and_constant_types():
    _, machine = design(
        '  <datamodel>\n    <data id="threshold" expr="true"/>\n'
        '    <data id="kick_angle" expr="1"/>\n  </datamodel>\n'
        '  <state id="A">\n'
        '    <transition id="R" target="A" lang="cpp" cond="robot-&gt;isReady()"/>\n'
        '    <transition id="T" target="A" cond="threshold"/>\n'
        '  </state>\n')
    found = check(machine, profile=SOCCER)
    assert condition_codes(found) == [("constant-type", None, "warning"),
                                      ("raw-condition", "R", "warning")]


def test_fsc_check_reports_condition_diagnostics(tmp_path):
    path = tmp_path / "d.fsc"
    text, _ = design('  <state id="A">\n'
                     '    <transition id="T" target="A" cond="robot.ball.distance"/>\n'
                     '  </state>\n')
    path.write_text(text)
    result = CliRunner().invoke(check_command, [str(path)])
    assert result.exit_code == 1
    assert f"{path}:4:41: error: transition 'T' of state 'A': a condition must be bool" \
        in result.output


def test_fsc_check_points_at_a_broken_profile(tmp_path):
    (tmp_path / "mine.platform.toml").write_text(
        'name = "mine"\n[robot]\nready = "bool"\nspeed = "flaot"\n')
    path = tmp_path / "d.fsc"
    path.write_text(design('  <state id="A"/>\n', platform="mine.platform.toml")[0])
    result = CliRunner().invoke(check_command, [str(path)])
    assert result.exit_code == 1
    profile = tmp_path / "mine.platform.toml"
    assert f"{profile}:4:1: error: platform 'mine.platform.toml': robot.speed: unknown type " \
        "'flaot'" in result.output
    assert "did you mean 'float'?" in result.output


def test_fsc_check_unknown_platform(tmp_path):
    path = tmp_path / "d.fsc"
    path.write_text(design('  <state id="A"/>\n', platform="socer")[0])
    result = CliRunner().invoke(check_command, [str(path)])
    assert result.exit_code == 1
    # the wording is the CLI's; the place and the suggestion are what this test is about
    line = next(x for x in result.output.splitlines() if x.startswith(f"{path}:2:72: error: "))
    assert "platform 'socer'" in line and "did you mean 'soccer'?" in line


def test_fsc_check_platform_option_checks_the_paper_figure_on_soccer():
    figure = DATA / "figure3.fsc"
    result = CliRunner().invoke(check_command, [str(figure), "--platform", "soccer"])
    assert result.exit_code == 0
    assert result.output.count("legacy C++ form") == 3
    assert " error: " not in result.output
    result = CliRunner().invoke(check_command, [str(figure), "--platform", "empty"])
    assert result.exit_code == 1
    assert "unknown robot field 'robot.ballknown' on platform 'empty'" in result.output
    assert "unknown action 'Kick' on platform 'empty'" in result.output
