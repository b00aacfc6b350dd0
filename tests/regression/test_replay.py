"""A recorded run passes; a changed design fails at the right step with a clear message; a
test of another design or version, or without inputs, is refused with its reason."""

from __future__ import annotations

import json

from recording import LINEBOT_INPUTS, copy_design, record

from fsc.app.design import open_design
from fsc.regression import FAILED, PASSED, REFUSED, read_test, replay


def run(design, test_path):
    opened = open_design(design)
    return replay(read_test(test_path), opened.machine, opened.profile, file=str(design))


def test_a_recorded_run_passes(tmp_path):
    design = copy_design(tmp_path)
    test = record(design, LINEBOT_INPUTS, tmp_path / "linebot.tests" / "basic.jsonl")
    outcome = run(design, test)
    assert outcome.status == PASSED, outcome.message()
    assert len(outcome.records) == 12 and outcome.message() == "passed (12 steps)"


def test_the_saved_test_carries_a_header_and_the_inputs_of_each_step(tmp_path):
    design = copy_design(tmp_path)
    test = record(design, LINEBOT_INPUTS, tmp_path / "t.jsonl")
    lines = [json.loads(line) for line in test.read_text().splitlines()]
    assert lines[0]["fsc-test"]["design"] == "LineFollower"
    assert len(lines[0]["fsc-test"]["sha256"]) == 64
    assert lines[1]["inputs"] == {"line.left": True}
    assert lines[2]["inputs"] == {"sonar.distance": 0.2}
    assert {"step", "state", "active", "actions", "transition"} <= set(lines[1])


def test_a_changed_condition_fails_at_the_first_step_that_differs(tmp_path):
    design = copy_design(tmp_path)
    test = record(design, LINEBOT_INPUTS, tmp_path / "t.jsonl")
    recorded = read_test(test)
    blocked_at = next(i for i, s in enumerate(recorded.steps)
                      if s.record["transition"] == "BlockedT")
    # the robot now stops only much closer to the obstacle
    design.write_text(design.read_text().replace(
        "robot.sonar.distance &lt; stop_distance", "robot.sonar.distance &lt; stop_distance / 4"))
    outcome = run(design, test)
    assert outcome.status == FAILED
    assert outcome.step == blocked_at
    assert outcome.message() == f"step {blocked_at}: transition: expected BlockedT, got none"
    lines = outcome.explain_lines()
    marked = [line for line in lines if line.startswith(">")]
    assert marked == [line for line in lines if line.startswith(f"> step {blocked_at}:")]
    assert "checked BlockedT=false" in marked[0]
    recorded_line = lines[lines.index(marked[0]) + 1]
    assert recorded_line.strip().startswith("recorded:") and "-> BlockedT" in recorded_line


def test_a_reordered_action_fails_on_the_actions(tmp_path):
    design = copy_design(tmp_path)
    test = record(design, LINEBOT_INPUTS, tmp_path / "t.jsonl")
    design.write_text(design.read_text().replace(
        '<action id="Stop"/>\n    <action id="Beep"/>',
        '<action id="Beep"/>\n    <action id="Stop"/>'))
    outcome = run(design, test)
    assert outcome.status == FAILED
    [mismatch] = outcome.mismatches
    assert mismatch.part == "actions"
    assert (mismatch.expected, mismatch.actual) == (["Stop", "Beep"], ["Beep", "Stop"])


def test_a_test_of_another_design_is_refused(tmp_path):
    design = copy_design(tmp_path)
    test = record(design, LINEBOT_INPUTS, tmp_path / "t.jsonl")
    design.write_text(design.read_text().replace('name="LineFollower"', 'name="Wanderer"'))
    outcome = run(design, test)
    assert outcome.status == REFUSED
    assert outcome.reason == ("recorded on the design 'LineFollower', not on 'Wanderer': "
                              "a test of another design")


def test_a_test_of_another_version_names_the_missing_states(tmp_path):
    design = copy_design(tmp_path)
    test = record(design, LINEBOT_INPUTS, tmp_path / "t.jsonl")
    design.write_text(design.read_text().replace('"Blocked"', '"Halted"'))
    outcome = run(design, test)
    assert outcome.status == REFUSED
    assert "another version of the design: it names state(s) Blocked" in outcome.reason
    assert "fsc diff" in outcome.reason


def test_a_plain_trace_without_inputs_is_refused(tmp_path):
    design = copy_design(tmp_path)
    trace = tmp_path / "plain.jsonl"
    trace.write_text('{"step": 0, "state": "Follow", "active": ["Follow"], '
                     '"actions": ["FollowLine"], "transition": null}\n')
    outcome = run(design, trace)
    assert outcome.status == REFUSED and "carries no inputs" in outcome.reason
