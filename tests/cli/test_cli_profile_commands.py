"""What a user's profile may make ``fsc generate`` / ``fsc build`` do: write only inside the
design's folder, run its build command as written, and say so before it runs."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from fsc.cli.main import cli

DESIGN = """<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" name="M"
       platform="p.platform.toml">
  <state id="A" x="0" y="0">
    <transition id="T" event="" cond="robot.go" target="A"/>
  </state>
</scxml>
"""


def _design(folder: Path, profile_tail: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "p.platform.toml").write_text(
        'name = "p"\n[robot]\ngo = "bool"\n' + profile_tail, encoding="utf-8")
    design = folder / "m.fsc"
    design.write_text(DESIGN, encoding="utf-8")
    return design


def test_a_profile_output_folder_may_not_leave_the_design_folder(tmp_path):
    design = _design(tmp_path / "d", '[codegen]\ntarget = "python"\noutput = "../../escaped"\n')
    result = CliRunner().invoke(cli, ["generate", str(design)])
    assert result.exit_code == 2, result.output
    assert "leads outside the design's folder" in result.output
    assert "p.platform.toml:6:1: error:" in result.output
    assert not (tmp_path.parent / "escaped").exists()
    given = CliRunner().invoke(cli, ["generate", str(design), "-o", str(tmp_path / "mine")])
    assert given.exit_code == 0, given.output  # the user may aim it anywhere


def test_a_build_command_with_shell_braces_runs_as_written(tmp_path):
    design = _design(tmp_path / "d", '[codegen]\ntarget = "python"\n'
                                     '[build]\ncommand = "echo n=${#HOME} {{ program }} {#"\n')
    result = CliRunner().invoke(cli, ["build", str(design)])
    assert result.exit_code == 0, result.output
    assert "internal error" not in result.output
    assert "[build] command of platform profile 'p'" in result.output
    assert str(tmp_path / "d" / "p.platform.toml") in result.output
    assert "n=" in result.output and " m {#" in result.output
