"""``fsc check`` on wrong and hostile input: one clear line, SPEC §7's exit codes 0/1/2."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_cases import (
    BROKEN_CONDITION,
    FLAT,
    STRIKER,
    assert_clean_failure,
    assert_usage_error,
    flat_on,
    fsc,
)

from fsc.platform.profile import SUFFIX


def check_failure(result, code, *words):
    return assert_clean_failure(result, code, *words, stream="stdout")


@pytest.fixture
def work(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_missing_file(work):
    check_failure(fsc("check", "nope.fsc"), 2,
                  "nope.fsc: error: cannot read: No such file or directory")


def test_a_folder_instead_of_a_file(work):
    check_failure(fsc("check", work), 2, "it is a folder, not a design file")


def test_a_path_through_a_file(work):
    (work / "a.fsc").write_text(FLAT)
    check_failure(fsc("check", "a.fsc/b.fsc"), 2, "a.fsc/b.fsc: error: cannot read")


def test_unreadable_file(work, monkeypatch):
    # as root chmod 000 still reads: make the read itself fail the way it does for a user
    design = work / "secret.fsc"
    design.write_text(FLAT)
    real = Path.read_bytes

    def denied(self):
        if self.name == "secret.fsc":
            raise PermissionError(13, "Permission denied", str(self))
        return real(self)

    monkeypatch.setattr(Path, "read_bytes", denied)
    check_failure(fsc("check", "secret.fsc"), 2,
                  "secret.fsc: error: cannot read: Permission denied")


def test_not_xml_points_at_line_and_column(work):
    Path("notes.fsc").write_text("these are my notes\n")
    check_failure(fsc("check", "notes.fsc"), 2, "notes.fsc:1:1: error: not an XML")


def test_malformed_xml_points_at_its_line_and_column(work):
    Path("cut.fsc").write_text(FLAT.replace('y="200">', 'y="200"'))
    # the parser notices the missing ">" where the next element starts
    line = check_failure(fsc("check", "cut.fsc"), 2, "cut.fsc:8:5:")
    assert "error: malformed XML" in line


def test_not_utf8(work):
    Path("latin.fsc").write_bytes(FLAT.replace("Flat", "Fl\xe4t").encode("latin-1"))
    check_failure(fsc("check", "latin.fsc"), 2, "latin.fsc:", "not UTF-8")


def test_a_platform_profile_given_as_the_design(work):
    profile = Path("robot" + SUFFIX)
    profile.write_text('name = "robot"\n')
    check_failure(fsc("check", profile), 2, f"{profile}:1:1: error: not an XML")


def test_design_with_errors_exits_1_at_the_condition(work):
    Path("bad.fsc").write_text(BROKEN_CONDITION)
    result = fsc("check", "bad.fsc")
    assert result.exit_code == 1
    assert result.stdout.startswith("bad.fsc:4:")
    assert ": error: " in result.stdout and "Traceback" not in result.output


def test_design_naming_an_unknown_platform_exits_1_once_worded(work):
    Path("p.fsc").write_text(flat_on("marsrover"))
    result = fsc("check", "p.fsc")
    assert result.exit_code == 1
    (line,) = result.stdout.splitlines()
    assert line.startswith("p.fsc:2:") and "no platform 'marsrover'" in line
    assert line.count("marsrover'") == 1  # not "platform 'x': no platform 'x'"


def test_unknown_platform_option_is_a_usage_error(work):
    Path("a.fsc").write_text(FLAT)
    assert_clean_failure(fsc("check", "a.fsc", "--platform", "marsrover"), 2,
                         "fsc check: error: --platform marsrover: no platform 'marsrover'")


def test_platform_option_naming_a_folder(work):
    Path("a.fsc").write_text(FLAT)
    Path("profiles").mkdir()
    assert_clean_failure(fsc("check", "a.fsc", "--platform", "profiles"), 2,
                         "profiles is a folder, not a platform profile")


def test_platform_option_with_broken_toml_points_into_the_profile(work):
    Path("a.fsc").write_text(FLAT)
    Path("bad" + SUFFIX).write_text('name = "bad\n')
    result = fsc("check", "a.fsc", "--platform", "bad" + SUFFIX)
    assert result.exit_code == 2 and "Traceback" not in result.output
    first, second = result.stderr.splitlines()
    assert first.startswith(f"bad{SUFFIX}:1:") and "error: invalid TOML" in first
    assert second == f"fsc check: error: --platform bad{SUFFIX}: the profile has errors"


def test_platform_option_path_is_relative_to_the_working_folder(work):
    """Not to the design's folder: the user typed the path from where they stand."""
    designs = work / "designs"
    designs.mkdir()
    (designs / "s.fsc").write_bytes(STRIKER.read_bytes())
    Path("mine" + SUFFIX).write_text('name = "mine"\n[robot]\nballknown = "bool"\n')
    result = fsc("check", "designs/s.fsc", "--platform", "mine" + SUFFIX)
    # the profile was found (no usage error) and used: it lacks robot.ball.distance
    assert result.exit_code == 1, result.output
    assert "ball.distance" in result.stdout


def test_worst_outcome_wins_over_several_files(work):
    Path("good.fsc").write_text(FLAT)
    Path("bad.fsc").write_text(BROKEN_CONDITION)
    assert fsc("check", "good.fsc", "bad.fsc").exit_code == 1
    assert fsc("check", "good.fsc", "bad.fsc", "missing.fsc").exit_code == 2


def test_no_file_at_all_is_a_usage_error(work):
    assert_usage_error(fsc("check"), "Missing argument")


def test_an_unknown_option_is_a_usage_error(work):
    assert_usage_error(fsc("check", "a.fsc", "--colour"), "No such option")


def test_fsc_check_on_a_clean_design_prints_nothing(work):
    Path("a.fsc").write_text(FLAT)
    result = fsc("check", "a.fsc")
    assert result.exit_code == 0 and result.output == ""


@pytest.mark.parametrize("name", ["check", "run", "generate", "export"])
def test_standard_scxml_given_as_a_design_says_how_to_import_it(work, name):
    Path("a.fsc").write_text(FLAT)
    assert fsc("export", "a.fsc", "--to", "scxml", "a.scxml").exit_code == 0
    extra = {"run": ["--steps", "1"], "export": ["--to", "scxml", "b.scxml"]}.get(name, [])
    result = fsc(name, "a.scxml", *extra)
    assert result.exit_code == 1 and "Traceback" not in result.output
    hint = "a.scxml: note: this looks like standard SCXML, not an .fsc design: " \
        "'fsc import a.scxml' turns it into one"
    assert hint in result.output.splitlines()


def test_a_broken_fsc_design_gets_no_import_hint(work):
    Path("bad.fsc").write_text(BROKEN_CONDITION)
    assert "fsc import" not in fsc("check", "bad.fsc").output
