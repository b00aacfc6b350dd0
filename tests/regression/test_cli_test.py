"""``fsc run --save-test`` then ``fsc test``: discovery by convention, exit codes, --explain,
JUnit XML; a run saved from the soccer simulator replays without the simulator."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from click.testing import CliRunner
from recording import LINEBOT_INPUTS, copy_design

from fsc.cli.main import cli

TESTS = Path(__file__).resolve().parents[1]
REPO = TESTS.parent


def fsc(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def saved(tmp_path, name="basic"):
    design = copy_design(tmp_path)
    folder = tmp_path / "linebot.tests"
    folder.mkdir(exist_ok=True)
    result = fsc("run", design, "--inputs", LINEBOT_INPUTS, "--save-test", folder / f"{name}.jsonl")
    assert result.exit_code == 0, result.output
    assert f"test of 12 steps saved to {folder / name}.jsonl" in result.stderr
    return design, folder / f"{name}.jsonl"


def test_tests_beside_the_design_are_found_and_pass(tmp_path):
    design, _ = saved(tmp_path)
    saved(tmp_path, "again")
    result = fsc("test", design)
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines()[-1] == "2 passed, 0 failed"
    assert "PASS" in result.stdout and "basic.jsonl: passed (12 steps)" in result.stdout


def test_a_failure_exits_1_explains_and_writes_junit(tmp_path):
    design, test = saved(tmp_path)
    design.write_text(design.read_text().replace("robot.battery &lt; low_battery",
                                                 "robot.battery &lt; 0"))
    junit = tmp_path / "results.xml"
    result = fsc("test", design, test, "--explain", "--junit", junit)
    assert result.exit_code == 1
    [fail] = [line for line in result.stdout.splitlines() if line.startswith("FAIL")]
    assert fail.endswith("transition: expected TiredT, got none")
    assert ", battery=" in result.stdout and "recorded:" in result.stdout
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite is not None and suite.get("failures") == "1" and suite.get("tests") == "1"
    failure = suite.find("testcase/failure")
    assert failure is not None and "expected TiredT" in failure.get("message", "")


def test_a_refused_test_is_an_error_in_junit(tmp_path):
    design, test = saved(tmp_path)
    design.write_text(design.read_text().replace('"Home"', '"Dock"'))
    junit = tmp_path / "results.xml"
    result = fsc("test", design, "--junit", junit)
    assert result.exit_code == 1
    assert "REFUSED" in result.stdout and "state(s) Home" in result.stdout
    assert ET.parse(junit).getroot().get("errors") == "1"


def test_no_tests_is_unusable_input(tmp_path):
    design = copy_design(tmp_path)
    result = fsc("test", design)
    assert result.exit_code == 2
    assert "no tests for" in result.stderr and "linebot.tests" in result.stderr


def test_a_broken_test_file_names_its_line(tmp_path):
    design = copy_design(tmp_path)
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"fsc-test": {"version": 1}}\n{"step": 0\n')
    result = fsc("test", design, bad)
    assert result.exit_code == 2
    assert f"{bad}:2:" in result.stderr and "not JSON" in result.stderr
    assert "Traceback" not in result.output


def test_a_run_saved_from_the_simulator_replays_without_it(tmp_path):
    pytest.importorskip("dm_control")
    design = tmp_path / "striker.fsc"
    design.write_text((REPO / "examples" / "striker.fsc").read_text())
    test = tmp_path / "striker.tests" / "seed2.jsonl"
    test.parent.mkdir()
    result = fsc("run", design, "--sim", "soccer", "--steps", "250", "--seed", "2",
                 "--save-test", test)
    assert result.exit_code == 0, result.output
    assert fsc("test", design).exit_code == 0
    design.write_text(design.read_text().replace("robot.ball.distance &lt; threshold",
                                                 "robot.ball.distance &lt; threshold / 2"))
    failed = fsc("test", design, "--explain")
    assert failed.exit_code == 1
    assert "transition: expected CloseEnoughT, got none" in failed.stdout
    assert "robot ball.distance=" in failed.stdout


def test_a_changed_action_argument_fails_on_the_arguments(tmp_path):
    source = TESTS / "data" / "behaviour"
    for name in ("params_declared.fsc", "params_declared.inputs.jsonl", "clock.platform.toml"):
        (tmp_path / name).write_text((source / name).read_text())
    design = tmp_path / "params_declared.fsc"
    test = tmp_path / "t.jsonl"
    assert fsc("run", design, "--inputs", tmp_path / "params_declared.inputs.jsonl",
               "--save-test", test).exit_code == 0
    design.write_text(design.read_text().replace('<param name="speed" expr="1"/>',
                                                 '<param name="speed" expr="2"/>'))
    result = fsc("test", design, test)
    assert result.exit_code == 1
    assert "step 0: args: expected [{x=1.5, y=0.0, speed=1.0}], got [{x=1.5, y=0.0, " \
           "speed=2.0}]" in result.stdout
