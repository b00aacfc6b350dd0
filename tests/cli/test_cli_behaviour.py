"""``fsc run`` and ``fsc check`` on SPEC section 8 bad input: one clear located line, exit 1 or
2, no traceback, nothing written."""

from __future__ import annotations

from pathlib import Path

from cli_cases import assert_clean_failure, fsc, jsonl

BEHAVIOUR = Path(__file__).parents[1] / "data" / "behaviour"


def test_time_going_backwards_in_the_inputs_names_its_line(tmp_path):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(jsonl({"@time": 1.0}, {}, {"@time": 0.5}))
    trace = tmp_path / "trace.jsonl"
    result = fsc("run", BEHAVIOUR / "at_time.fsc", "--inputs", inputs, "--trace", trace)
    assert_clean_failure(result, 2, f"{inputs}:3:", "'@time' goes backwards: 0.5 after 1.0")
    assert not trace.exists()


def test_a_time_that_is_not_a_number_names_its_line(tmp_path):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text('{"@time": "noon"}\n')
    result = fsc("run", BEHAVIOUR / "at_time.fsc", "--inputs", inputs)
    assert_clean_failure(result, 2, f"{inputs}:1:", "'@time' must be a number of seconds")


def test_a_design_with_a_broken_include_does_not_run(tmp_path):
    design = tmp_path / "d.fsc"
    design.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<scxml xmlns="http://www.w3.org/'
                      '2005/07/scxml" version="1.0">\n  <state id="A" src="gone.fsc"/>\n'
                      '</scxml>\n')
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(jsonl({}))
    trace = tmp_path / "trace.jsonl"
    result = fsc("run", design, "--inputs", inputs, "--trace", trace)
    assert result.exit_code == 1, result.output
    assert f"{design}:3:22: error: state 'A': cannot include 'gone.fsc'" in result.output
    assert "Traceback" not in result.output and not trace.exists()


def test_a_missing_parameter_is_an_error_at_its_action(tmp_path):
    (tmp_path / "clock.platform.toml").write_text((BEHAVIOUR / "clock.platform.toml").read_text())
    design = tmp_path / "d.fsc"
    design.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<scxml xmlns="http://www.w3.org/'
                      '2005/07/scxml" version="1.0" platform="clock.platform.toml">\n'
                      '  <state id="A">\n    <action id="Walk"/>\n  </state>\n</scxml>\n')
    result = fsc("check", "--no-solver", design)
    assert result.exit_code == 1, result.output
    assert f"{design}:4:17: error: state 'A': action 'Walk' needs parameter 'x'" in result.output


def test_runs_an_including_design_with_full_ids():
    result = fsc("run", BEHAVIOUR / "nested_outer.fsc", "--inputs",
                 BEHAVIOUR / "nested_outer.inputs.jsonl", "--steps", "3")
    assert result.exit_code == 0, result.output
    assert '"active": ["Match", "Match.Fallen", "Match.Fallen.Rise"]' in result.stdout
