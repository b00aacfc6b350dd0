"""``fsc run`` on wrong and hostile input: bad inputs files with their line, impossible step
counts, outputs that cannot be written, designs with errors, Ctrl-C; never a traceback."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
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
    jsonl,
)

from fsc.trace import read_trace


@pytest.fixture
def work(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("flat.fsc").write_text(FLAT)
    Path("s.fsc").write_bytes(STRIKER.read_bytes())
    Path("in.jsonl").write_text(jsonl({"go": False}, {"go": True}, {}, {"go": False}))
    return tmp_path


def run(*args):
    return fsc("run", *args)


# ---- inputs ---------------------------------------------------------------------------------


def test_without_inputs_says_what_to_give(work):
    assert_clean_failure(run("flat.fsc"), 2,
                         "fsc run: error: nothing to run: give --inputs INPUTS.jsonl or --steps N")


def test_missing_inputs_file(work):
    assert_clean_failure(run("flat.fsc", "--inputs", "nope.jsonl"), 2,
                         "nope.jsonl: error: cannot read: No such file or directory")


def test_inputs_folder_is_a_usage_error(work):
    assert_usage_error(run("flat.fsc", "--inputs", "."), "--inputs", "is a directory")


def test_unreadable_inputs(work, monkeypatch):
    real = Path.read_text

    def denied(self, *args, **kw):
        if self.name == "in.jsonl":
            raise PermissionError(13, "Permission denied", str(self))
        return real(self, *args, **kw)

    monkeypatch.setattr(Path, "read_text", denied)
    assert_clean_failure(run("flat.fsc", "--inputs", "in.jsonl"), 2,
                         "in.jsonl: error: cannot read: Permission denied")


def test_inputs_not_utf8(work):
    Path("bin.jsonl").write_bytes(b'{"go": true}\n\xff\xfe\n')
    assert_clean_failure(run("flat.fsc", "--inputs", "bin.jsonl"), 2,
                         "bin.jsonl: error: cannot read: not UTF-8 text")


def test_bad_json_on_line_7_names_line_and_column_and_runs_nothing(work):
    Path("bad.jsonl").write_text(jsonl(*[{"go": True}] * 6) + '{"go": tru}\n')
    result = run("flat.fsc", "--inputs", "bad.jsonl")
    assert_clean_failure(result, 2, "bad.jsonl:7:8: error: not JSON")
    assert result.stdout == ""


def test_a_line_that_is_not_an_object(work):
    Path("list.jsonl").write_text("[1, 2]\n")
    assert_clean_failure(run("flat.fsc", "--inputs", "list.jsonl"), 2,
                         "list.jsonl:1: error: expected a JSON object")


def test_a_value_of_the_wrong_kind(work):
    Path("str.jsonl").write_text(jsonl({"go": True}, {"go": "yes"}))
    assert_clean_failure(run("flat.fsc", "--inputs", "str.jsonl"), 2,
                         "str.jsonl:2: error: field 'go': 'yes' is not a number or true/false")


def test_a_field_of_the_wrong_type_for_the_platform(work):
    Path("t.jsonl").write_text(jsonl({"ballknown": True}, {"ball": {"distance": True}}))
    result = run("s.fsc", "--inputs", "t.jsonl")
    assert_clean_failure(result, 2, "t.jsonl:2: error: field 'ball.distance' is float, not True")
    assert result.stdout == ""


def test_a_field_the_platform_lacks_is_reported_at_its_real_line(work):
    # blank lines do not count as steps but do count as lines of the file
    Path("x.jsonl").write_text('{"ballknown": true}\n\n\n{"wings": 2}\n')
    result = run("s.fsc", "--inputs", "x.jsonl", "--steps", "1")
    assert_clean_failure(result, 2,
                         "x.jsonl:4: error: the platform 'soccer' declares no robot field 'wings'")
    assert result.stdout == ""  # checked before the first step, even beyond --steps


def test_a_field_the_platform_lacks_is_refused_before_a_generated_back_end_runs(work):
    Path("x.jsonl").write_text(jsonl({"wings": 2}))
    result = run("s.fsc", "--inputs", "x.jsonl", "--backend", "python")
    assert_clean_failure(result, 2, "x.jsonl:1: error: the platform 'soccer' declares no")
    assert "generated program" not in result.stderr


def test_without_a_platform_a_field_cannot_become_a_group(work):
    Path("g.jsonl").write_text(jsonl({"go": True}, {"go": {"fast": True}}))
    assert_clean_failure(run("flat.fsc", "--inputs", "g.jsonl"), 2,
                         "g.jsonl:2: error: 'go' is a field, it cannot hold 'go.fast'")


def test_an_empty_inputs_file_is_nothing_to_run(work):
    Path("empty.jsonl").write_text("\n\n")
    assert_clean_failure(run("flat.fsc", "--inputs", "empty.jsonl"), 2,
                         "nothing to run: empty.jsonl has no input lines")


def test_an_empty_inputs_file_with_steps_runs_on_the_defaults(work):
    Path("empty.jsonl").write_text("")
    result = run("s.fsc", "--inputs", "empty.jsonl", "--steps", "2")
    assert result.exit_code == 0, result.output
    assert [json.loads(line)["state"] for line in result.stdout.splitlines()] == \
        ["SearchBallState"] * 2


# ---- options ---------------------------------------------------------------------------------


@pytest.mark.parametrize("steps", ["0", "-1", "many"])
def test_impossible_step_counts_are_usage_errors(work, steps):
    assert_usage_error(run("flat.fsc", "--inputs", "in.jsonl", "--steps", steps), "--steps")


def test_unknown_backend_is_a_usage_error_listing_the_choices(work):
    assert_usage_error(run("flat.fsc", "--inputs", "in.jsonl", "--backend", "java"),
                       "'java' is not one of", "engine")


def test_sim_with_inputs_is_refused(work):
    assert_clean_failure(run("s.fsc", "--sim", "soccer", "--inputs", "in.jsonl"), 2,
                         "--sim drives the design from the simulator")


# ---- outputs ---------------------------------------------------------------------------------


def test_trace_into_a_missing_folder_is_refused_before_running(work):
    result = run("flat.fsc", "--inputs", "in.jsonl", "--trace", "out/t.jsonl")
    assert_clean_failure(result, 2,
                         "fsc run: error: --trace out/t.jsonl: folder out does not exist")
    assert not Path("out").exists()


def test_trace_below_a_file_is_refused(work):
    assert_clean_failure(run("flat.fsc", "--inputs", "in.jsonl", "--trace", "flat.fsc/t.jsonl"),
                         2, "--trace flat.fsc/t.jsonl: flat.fsc is a file, not a folder")


def test_trace_into_a_folder_is_a_usage_error(work):
    assert_usage_error(run("flat.fsc", "--inputs", "in.jsonl", "--trace", "."), "--trace")


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc")
def test_trace_where_no_file_can_be_created(work):
    result = run("flat.fsc", "--inputs", "in.jsonl", "--trace", "/proc/x.jsonl")
    assert_clean_failure(result, 2, "fsc run: error: cannot write --trace /proc/x.jsonl: ")


def test_a_trace_that_cannot_be_written_keeps_the_old_one(work, monkeypatch):
    Path("t.jsonl").write_text("old\n")

    def full(*args, **kw):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("fsc.io.atomic.os.fsync", full)
    result = run("flat.fsc", "--inputs", "in.jsonl", "--trace", "t.jsonl")
    assert_clean_failure(result, 2, "cannot write --trace t.jsonl: No space left on device")
    assert Path("t.jsonl").read_text() == "old\n"


def test_picture_into_a_missing_folder_is_refused_before_the_simulator_starts(work):
    assert_clean_failure(run("s.fsc", "--sim", "soccer", "--picture", "pics/e.png"), 2,
                         "--picture pics/e.png: folder pics does not exist")


# ---- designs ---------------------------------------------------------------------------------


def test_missing_design(work):
    assert_clean_failure(run("nope.fsc", "--inputs", "in.jsonl"), 2,
                         "nope.fsc: error: cannot read: No such file or directory")


def test_not_xml_design_is_located(work):
    Path("n.fsc").write_text("hello")
    assert_clean_failure(run("n.fsc", "--inputs", "in.jsonl"), 2, "n.fsc:1:1: error: not an XML")


def test_design_with_errors_prints_each_at_the_start_of_its_line(work):
    Path("bad.fsc").write_text(BROKEN_CONDITION)
    result = run("bad.fsc", "--inputs", "in.jsonl")
    assert result.exit_code == 1 and result.stdout == ""
    assert result.stderr.startswith("bad.fsc:4:") and ": error: " in result.stderr
    assert "fsc run:" not in result.stderr  # editors jump to FILE:LINE:COL at line start


def test_design_naming_an_unknown_platform(work):
    Path("p.fsc").write_text(flat_on("marsrover"))
    assert_clean_failure(run("p.fsc", "--inputs", "in.jsonl"), 1,
                         "p.fsc:2:", "error: no platform 'marsrover'")


def test_a_field_never_given_without_a_platform_names_step_and_state(work):
    Path("none.jsonl").write_text(jsonl({}))
    line = assert_clean_failure(run("flat.fsc", "--inputs", "none.jsonl"), 1,
                                "flat.fsc: error: ")
    assert "step 0" in line and "Idle" in line and "robot.go" in line


# ---- Ctrl-C ----------------------------------------------------------------------------------

ACTIONS = """
calls = []

def work(robot):
    calls.append(1)
    if len(calls) == 3:
        STOP()

REG = {"Beep": work, "Work": work}
"""


def test_ctrl_c_mid_run_writes_the_steps_done_and_exits_130(work):
    Path("stop.py").write_text("def STOP():\n    raise KeyboardInterrupt\n" + ACTIONS)
    result = run("flat.fsc", "--inputs", "in.jsonl", "--steps", "50", "--actions", "stop.py:REG",
                 "--trace", "t.jsonl")
    assert result.exit_code == 130, result.output
    assert "Traceback" not in result.output
    assert result.stderr.splitlines() == ["fsc run: interrupted after 2 steps",
                                          "fsc run: 2 steps written to t.jsonl (last state Idle)"]
    assert [r.transition for r in read_trace("t.jsonl")] == [None, "Start"]


def test_ctrl_c_while_loading_exits_130_with_one_line(work):
    Path("slow.py").write_text("raise KeyboardInterrupt\nREG = {}\n")
    result = run("flat.fsc", "--inputs", "in.jsonl", "--actions", "slow.py:REG")
    assert result.exit_code == 130
    assert result.stderr.strip() == "fsc run: interrupted"


@pytest.mark.skipif(not hasattr(signal, "SIGINT") or os.name != "posix", reason="POSIX signals")
def test_a_real_sigint_in_a_real_process(work):
    """The signal itself, as a terminal's Ctrl-C sends it, to the installed entry point."""
    Path("sig.py").write_text(
        "import os, signal\n\ndef STOP():\n    os.kill(os.getpid(), signal.SIGINT)\n" + ACTIONS)
    proc = subprocess.run([sys.executable, "-m", "fsc.cli.main", "run", "flat.fsc",
                           "--inputs", "in.jsonl", "--steps", "50", "--actions", "sig.py:REG"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 130, proc.stderr
    assert proc.stderr.strip() == "fsc run: interrupted after 2 steps"
    assert "Traceback" not in proc.stderr
    assert len(proc.stdout.splitlines()) == 2  # the steps done are still printed


def test_design_whose_profile_is_broken_toml_points_into_the_profile(work):
    Path("bad.platform.toml").write_text('name = "bad\n')
    Path("b.fsc").write_text(flat_on("bad.platform.toml"))
    line = assert_clean_failure(run("b.fsc", "--inputs", "in.jsonl"), 1,
                                "bad.platform.toml:1:")
    assert "error: " in line and "invalid TOML" in line


@pytest.mark.parametrize("victim", ["in.jsonl", "flat.fsc", "./flat.fsc"])
def test_trace_over_an_input_is_refused_and_the_input_kept(work, victim):
    before = Path(victim).read_bytes()
    result = run("flat.fsc", "--inputs", "in.jsonl", "--trace", victim)
    assert_clean_failure(result, 2, f"fsc run: error: --trace {victim} is also an input here")
    assert Path(victim).read_bytes() == before


def test_an_action_that_makes_the_next_input_unfit_is_a_step_error(work):
    Path("reshape.py").write_text("def beep(robot):\n    robot.power = 5\n\n"
                                  "REG = {'Beep': beep, 'Work': lambda robot: None}\n")
    Path("p.jsonl").write_text(jsonl({"go": False}, {"power": {"level": 1}}))
    result = run("flat.fsc", "--inputs", "p.jsonl", "--actions", "reshape.py:REG")
    line = assert_clean_failure(result, 1, "flat.fsc: error: step 1: its input no longer fits")
    assert "'power' is a field" in line
    assert len(result.stdout.splitlines()) == 1  # step 0 ran and is shown


def test_located_messages_stay_at_line_start_with_spaces_in_the_name(work):
    Path("my inputs.jsonl").write_text(jsonl({"go": "on"}))
    assert_clean_failure(run("flat.fsc", "--inputs", "my inputs.jsonl"), 2,
                         "my inputs.jsonl:1: error: field 'go'")
    result = run("flat.fsc", "--inputs", "my inputs.jsonl")
    assert result.stderr.startswith("my inputs.jsonl:1: ")
