"""Trace lines with ``args`` (SPEC section 8.2) and inputs with ``"@time"`` (section 8.1)."""

import json

import pytest

from fsc.trace import StepRecord, TraceError, read_inputs, read_trace, write_trace


def test_args_come_right_after_actions_and_round_trip(tmp_path):
    record = StepRecord(3, "Aim", ("Aim",), ("Walk", "Stand"), "GoT", None,
                        ({"x": 1.5, "fast": True}, {}))
    line = record.to_json()
    assert line == ('{"step": 3, "state": "Aim", "active": ["Aim"], "actions": ["Walk", '
                    '"Stand"], "args": [{"x": 1.5, "fast": true}, {}], "transition": "GoT"}')
    out = tmp_path / "t.jsonl"
    write_trace([record], out)
    assert read_trace(out) == [record]


def test_a_record_without_parameters_has_no_args_key():
    assert "args" not in StepRecord(0, "A", ("A",), ("Kick",), None).to_json_dict()


@pytest.mark.parametrize("args", [[{}], [{"x": "far"}, {}], {"x": 1}, [[1], {}]])
def test_malformed_args_are_refused_with_the_line(tmp_path, args):
    out = tmp_path / "t.jsonl"
    out.write_text(json.dumps({"step": 0, "state": "A", "active": ["A"],
                               "actions": ["P", "Q"], "args": args, "transition": None}) + "\n")
    with pytest.raises(TraceError, match=r"t.jsonl:1: 'args' must be"):
        read_trace(out)


def test_inputs_keep_time_and_refuse_it_going_backwards(tmp_path):
    good = tmp_path / "in.jsonl"
    good.write_text('{"@time": 0.5, "a": 1}\n{}\n{"@time": 0.5}\n{"@time": 2}\n')
    assert read_inputs(good) == [{"@time": 0.5, "a": 1}, {}, {"@time": 0.5},
                                 {"@time": 2.0}]
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"@time": 1.0}\n{"a": 1}\n{"@time": 0.75}\n')
    with pytest.raises(TraceError, match=r"bad.jsonl:3: '@time' goes backwards: 0.75 after 1.0"):
        read_inputs(bad)


@pytest.mark.parametrize("value", ['"soon"', "true", "null", "[1]"])
def test_inputs_time_must_be_a_number(tmp_path, value):
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{}\n{"@time": ' + value + "}\n")
    with pytest.raises(TraceError, match=r"bad.jsonl:2: '@time' must be a number of seconds"):
        read_inputs(bad)
