"""Hostile inputs, profiles and conditions give one clear error line, never exit 3."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from fsc.cli.main import cli

DESIGN = """<?xml version="1.0" encoding="UTF-8"?>
<scxml xmlns="http://www.w3.org/2005/07/scxml" version="1.0" initial="A" name="M"{platform}>
  <state id="A" x="0" y="0">
    <transition id="T" event="" cond="{cond}" target="B"/>
  </state>
  <state id="B" x="0" y="0"/>
</scxml>
"""


def design(folder: Path, cond: str = "robot.go", platform: str = "") -> Path:
    path = folder / "m.fsc"
    attribute = f' platform="{platform}"' if platform else ""
    path.write_text(DESIGN.format(cond=cond, platform=attribute), encoding="utf-8")
    return path


def run(*args: str):
    result = CliRunner().invoke(cli, list(args))
    assert "internal error" not in result.output and result.exception is None or \
        isinstance(result.exception, SystemExit), result.output
    return result


def one_error_line(output: str) -> str:
    lines = [line for line in output.splitlines() if "error:" in line]
    assert len(lines) == 1, output[:2000]
    assert len(lines[0]) < 400, lines[0][:400]
    return lines[0]


def test_inputs_nested_a_thousand_deep(tmp_path):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text('{"go": true}\n' + '{"a": ' * 1000 + "1" + "}" * 1000 + "\n",
                      encoding="utf-8")
    result = run("run", str(design(tmp_path)), "--inputs", str(inputs))
    assert result.exit_code == 2
    assert f"{inputs}:2" in one_error_line(result.output)


@pytest.mark.parametrize("field", ["apply", "set", "apply.x"])
def test_an_input_named_like_a_method_of_the_robot(tmp_path, field):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(json.dumps({"go": True, field: 1}) + "\n", encoding="utf-8")
    result = run("run", str(design(tmp_path)), "--inputs", str(inputs))
    assert result.exit_code == 2
    assert "the robot object uses the name" in one_error_line(result.output)


def test_a_condition_reading_a_method_of_the_robot(tmp_path):
    result = run("check", str(design(tmp_path, cond="robot.apply")))
    assert result.exit_code == 1
    assert "robot.apply" in one_error_line(result.output)


def test_a_profile_field_named_like_a_method(tmp_path):
    (tmp_path / "p.platform.toml").write_text('name = "p"\n[robot]\nset = "bool"\n'
                                              'go = "bool"\n', encoding="utf-8")
    result = run("check", str(design(tmp_path, platform="p.platform.toml")))
    assert result.exit_code in (1, 2)
    assert "p.platform.toml:3" in one_error_line(result.output)


def test_a_profile_nested_deeply(tmp_path):
    (tmp_path / "p.platform.toml").write_text(
        'name = "p"\n[robot]\ngo = "bool"\n[codegen]\nx = ' + "[" * 2000 + "]" * 2000 + "\n",
        encoding="utf-8")
    result = run("check", str(design(tmp_path, platform="p.platform.toml")))
    assert result.exit_code in (1, 2)
    assert "nested more than" in one_error_line(result.output)


def test_a_ten_megabyte_value_is_not_echoed(tmp_path):
    inputs = tmp_path / "in.jsonl"
    inputs.write_text(json.dumps({"go": "x" * 10_000_000}) + "\n", encoding="utf-8")
    result = run("run", str(design(tmp_path)), "--inputs", str(inputs))
    assert result.exit_code == 2
    one_error_line(result.output)


def test_a_design_file_name_that_is_not_utf8(tmp_path):
    import os
    import shutil
    import subprocess

    good = design(tmp_path)
    bad = tmp_path / os.fsdecode(b"bad\xff.fsc")
    good.rename(bad)
    assert run("check", str(bad)).exit_code == 0
    result = run("generate", str(bad), "--target", "cpp", "-o", str(tmp_path / "out"))
    assert result.exit_code == 0, result.output
    if shutil.which("g++") and shutil.which("make"):  # the #line name compiles as written
        done = subprocess.run(["make"], cwd=tmp_path / "out", capture_output=True, check=False)
        assert done.returncode == 0, done.stdout + done.stderr


def test_a_megabyte_id_is_not_echoed_whole(tmp_path):
    big = "x" * 1_000_000
    path = tmp_path / "m.fsc"
    path.write_text(DESIGN.format(cond="robot.go", platform="").replace(
        'id="T"', f'id="T{big}-"').replace('target="B"', f'target="B{big}"'),
        encoding="utf-8")
    result = run("check", str(path))
    assert result.exit_code == 1
    lines = [line for line in result.output.splitlines() if "error:" in line]
    assert lines and all(len(line) < 400 for line in lines)
