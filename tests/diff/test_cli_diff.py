"""``fsc diff``: exit 0 same / 1 different / 2 unusable, text and JSON, the outline."""

from __future__ import annotations

import json

from click.testing import CliRunner
from designs import BASE, edit

from fsc.cli.main import cli


def fsc(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_same_designs_exit_0_and_print_nothing(tmp_path):
    a, b = write(tmp_path, "a.fsc", BASE), write(tmp_path, "b.fsc", BASE)
    result = fsc("diff", a, b)
    assert result.exit_code == 0 and result.stdout == ""


def test_different_designs_exit_1_with_one_line_a_change(tmp_path):
    a = write(tmp_path, "a.fsc", BASE)
    b = write(tmp_path, "b.fsc", edit('expr="0.3"', 'expr="0.5"'))
    result = fsc("diff", a, b)
    assert result.exit_code == 1
    assert result.stdout == "constant threshold: 0.3 -> 0.5\n"


def test_layout_only_is_still_a_difference(tmp_path):
    a = write(tmp_path, "a.fsc", BASE)
    b = write(tmp_path, "b.fsc", edit('x="100" y="100"', 'x="110" y="100"'))
    result = fsc("diff", a, b, "--format", "json")
    assert result.exit_code == 1
    data = json.loads(result.stdout)
    assert data["behaviour_changed"] is False and data["layout"]["moved"] == ["Search"]
    assert data["old"] == str(a) and data["new"] == str(b)


def test_an_unreadable_design_is_one_located_error_and_exit_2(tmp_path):
    a = write(tmp_path, "a.fsc", BASE)
    bad = write(tmp_path, "bad.fsc", "<scxml")
    result = fsc("diff", a, bad)
    assert result.exit_code == 2
    assert result.stderr.startswith(f"{bad}:1:") and ": error: " in result.stderr
    assert "Traceback" not in result.output
    missing = fsc("diff", a, tmp_path / "nope.fsc")
    assert missing.exit_code == 2 and "Traceback" not in missing.output


def test_textconv_prints_the_outline_of_one_design(tmp_path):
    a = write(tmp_path, "a.fsc", BASE)
    result = fsc("diff", "--textconv", a)
    assert result.exit_code == 0
    assert "state GoTo\n  actions GoToPose\n  1. LostT -> Search when !robot.ballknown\n" \
        in result.stdout


def test_a_wrong_number_of_files_is_a_usage_error(tmp_path):
    a = write(tmp_path, "a.fsc", BASE)
    result = fsc("diff", a)
    assert result.exit_code == 2 and "OLD.fsc NEW.fsc" in result.stderr
