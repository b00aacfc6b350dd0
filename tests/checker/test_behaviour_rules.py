"""The checker's SPEC section 8 rules: every new error at its line and column, the included
designs checked in their own files, and no change for designs that do not use section 8."""

from pathlib import Path

import pytest
from click.testing import CliRunner

from fsc.behaviour_rules import rules as behaviour_rules
from fsc.checker import RULES, check
from fsc.cli.main import cli
from fsc.io.fsc_format import read_fsc
from fsc.platform import load_profile

TESTS = Path(__file__).parents[1]
BEHAVIOUR = TESTS / "data" / "behaviour"
CLOCK = BEHAVIOUR / "clock.platform.toml"


def design(tmp_path: Path, body: str, attrs: str = "", name: str = "d.fsc") -> Path:
    path = tmp_path / name
    path.write_text('<?xml version="1.0" encoding="UTF-8"?>\n'
                    f'<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0"{attrs}>\n'
                    f"{body}\n</scxml>\n", encoding="utf-8")
    return path


def found(path: Path, profile=None):
    machine = read_fsc(path).machine
    return [(d.line, d.column, d.code, d.message)
            for d in check(machine, profile=profile, file=str(path)) if d.is_error]


def test_parameters_are_checked_against_the_profile(tmp_path):
    (tmp_path / "clock.platform.toml").write_text(CLOCK.read_text())
    path = design(tmp_path, '''  <state id="A">
    <action id="Walk">
      <param name="speed" expr="true"/>
      <param name="spede" expr="1"/>
      <param name="speed" expr="2"/>
    </action>
    <action id="Kick">
      <param name="power" expr="robot.bx"/>
    </action>
    <action id="Wait">
      <param name="x" expr="1 +"/>
    </action>
  </state>''', ' platform="clock.platform.toml"')
    errors = found(path, load_profile(str(tmp_path / "clock.platform.toml")))
    assert [e[:3] for e in errors] == [
        (4, 17, "missing-param"),
        (5, 33, "param-type"),
        (6, 20, "unknown-param"),
        (7, 20, "duplicate-param"),
        (10, 33, "param-type"),
        (13, 20, "unknown-param"),
        (13, 31, "condition-syntax"),
    ]
    messages = [e[3] for e in errors]
    assert "needs parameter 'x' (float, m)" in messages[0]
    assert "parameter 'speed' is float, but this is bool" in messages[1]
    assert "did you mean 'speed'?" in messages[2]
    assert "parameter 'power' is int, but this is float" in messages[4]


def test_without_a_platform_parameters_are_checked_for_syntax_and_names_only(tmp_path):
    path = design(tmp_path, '''  <state id="A">
    <action id="Anything">
      <param name="x" expr="robot.whatever * 2"/>
      <param name="t" expr="state.time"/>
      <param name="bad" expr="robot.__class__"/>
    </action>
  </state>''')
    assert [e[:3] for e in found(path)] == [(7, 37, "underscore-name")]


def test_state_names_where_they_mean_nothing(tmp_path):
    path = design(tmp_path, '''  <datamodel>
    <data id="state" expr="1"/>
    <data id="t" expr="state.time"/>
  </datamodel>
  <state id="A">
    <transition id="T" event="" cond="state.time &gt; true" target="A"/>
    <transition id="U" event="" cond="state.what &gt; 1" target="A"/>
  </state>''')
    errors = [e[:3] for e in found(path)]
    assert errors == [(4, 15, "state-name"), (5, 24, "bad-constant"), (5, 24, "state-name"),
                      (8, 55, "type-mismatch"), (9, 39, "unknown-name")]


def test_a_bad_order_is_an_error_at_the_attribute(tmp_path):
    path = design(tmp_path, '  <state id="A"/>', ' order="decide-then-act"')
    [(line, column, code, message)] = found(path)
    assert (line, column, code) == (2, 69, "bad-order")
    assert "did you mean 'decide-act'?" in message


def test_include_errors_and_the_included_designs_own_errors(tmp_path):
    design(tmp_path, '  <state id="X">\n    <transition id="T" event="" target="Nowhere"/>\n'
           '  </state>', name="sub.fsc")
    path = design(tmp_path, '  <state id="A" src="sub.fsc"/>\n  <state id="B" src="none.fsc"/>')
    errors = found(path)
    assert [(e[0], e[1], e[2]) for e in errors] == [(4, 22, "include-unreadable"),
                                                    (4, 41, "unknown-target")]
    machine = read_fsc(path).machine
    by_code = {d.code: d for d in check(machine, file=str(path))}
    assert Path(by_code["unknown-target"].file).name == "sub.fsc"
    assert Path(by_code["include-unreadable"].file).name == "d.fsc"


def test_fsc_check_reports_an_include_cycle_and_exits_1(tmp_path):
    design(tmp_path, '  <state id="InB" src="b.fsc"/>', name="a.fsc")
    design(tmp_path, '  <state id="InA" src="a.fsc"/>', name="b.fsc")
    result = CliRunner().invoke(cli, ["check", "--no-solver", str(tmp_path / "a.fsc")])
    assert result.exit_code == 1, result.output
    assert "b.fsc:3:24: error: state 'InA': including 'a.fsc' makes a cycle of includes: " \
        "a.fsc -> b.fsc -> a.fsc" in result.output


def test_the_golden_designs_are_clean():
    for path in sorted(BEHAVIOUR.glob("*.fsc")):
        machine = read_fsc(path).machine
        profile = load_profile(machine.platform, design_path=path) if machine.platform \
            else None
        assert found(path, profile) == [], path


@pytest.mark.parametrize("path", sorted((TESTS / "data").glob("*.fsc"))
                         + sorted((TESTS.parent / "examples").glob("*.fsc")),
                         ids=str)
def test_a_design_without_section_8_gets_exactly_the_diagnostics_of_before(path):
    machine = read_fsc(path).machine
    profile = load_profile(machine.platform, design_path=path) if machine.platform else None
    before = [r for r in RULES if r is not behaviour_rules]
    assert check(machine, profile=profile, file=str(path)) == \
        check(machine, profile=profile, file=str(path), rules=before)
