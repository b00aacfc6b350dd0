"""SPEC section 7 trace lines and run inputs (fsc.trace)."""

from __future__ import annotations

import io
import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fsc.trace import (
    InputRobot,
    StepRecord,
    TraceError,
    UnsetFieldError,
    flatten_input,
    read_inputs,
    read_trace,
    write_trace,
)

ids = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,8}", fullmatch=True)
records = st.builds(
    StepRecord,
    step=st.integers(0, 10**6),
    state=ids,
    active=st.lists(ids, min_size=1, max_size=4).map(tuple),
    actions=st.lists(ids, max_size=4).map(tuple),
    transition=st.none() | ids,
    checked=st.none() | st.lists(st.tuples(ids, st.none() | st.booleans()),
                                 max_size=4).map(tuple),
    args=st.none(),  # args must be parallel to actions: tests/engine/test_trace_args.py
    inputs=st.none() | st.dictionaries(
        st.sampled_from(["ballknown", "ball.distance", "pose.x", "n"]),
        st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=False,
                                                                allow_infinity=False),
        max_size=4),
)


def test_line_has_exactly_the_spec_keys_in_order():
    record = StepRecord(0, "SearchBallState", ("SearchBallState",), ("SearchObject",),
                        "BallKnownT")
    assert record.to_json() == ('{"step": 0, "state": "SearchBallState", "active": '
                                '["SearchBallState"], "actions": ["SearchObject"], '
                                '"transition": "BallKnownT"}')
    explained = StepRecord(1, "A", ("A",), (), None, (("T", False), ("U", True)))
    assert json.loads(explained.to_json())["checked"] == [["T", False], ["U", True]]


@given(st.lists(records, max_size=5))
def test_records_round_trip_through_a_trace_file(tmp_path_factory, rs):
    path = tmp_path_factory.mktemp("t") / "trace.jsonl"
    write_trace(rs, path)
    assert read_trace(path) == rs


def test_write_trace_to_a_stream():
    out = io.StringIO()
    write_trace([StepRecord(0, "A", ("A",), (), None)], out)
    assert out.getvalue().endswith("}\n") and out.getvalue().count("\n") == 1


@pytest.mark.parametrize("line, words", [
    ('{"step": 0}', "has no 'state'"),
    ('{"step": "0", "state": "A", "active": [], "actions": [], "transition": null}',
     "'step' must be an integer"),
    ('{"step": 0, "state": "A", "active": "A", "actions": [], "transition": null}',
     "lists of strings"),
    ('{"step": 0, "state": "A", "active": [], "actions": [], "transition": 3}',
     "'transition' must be a string or null"),
    ('{"step": 0, "state": "A", "active": [], "actions": [], "transition": null, '
     '"checked": [["T", 1]]}', "'checked' must be"),
    ("[1, 2]", "expected a JSON object"),
    ("{nope", "not JSON"),
])
def test_bad_trace_lines_name_file_and_line(tmp_path, line, words):
    path = tmp_path / "t.jsonl"
    good = StepRecord(0, "A", ("A",), (), None).to_json()
    path.write_text(f"{good}\n\n{line}\n")
    with pytest.raises(TraceError) as info:
        read_trace(path)
    assert str(info.value).startswith(f"{path}:3") and words in str(info.value)


def test_inputs_accept_dotted_names_and_nested_objects(tmp_path):
    path = tmp_path / "in.jsonl"
    path.write_text('{"ball": {"distance": 1.5, "seen": true}, "x": 1}\n'
                    '\n{"ball.distance": 2}\n')
    assert read_inputs(path) == [{"ball.distance": 1.5, "ball.seen": True, "x": 1},
                                 {"ball.distance": 2}]


@pytest.mark.parametrize("data, words", [
    ({"x": "text"}, "not a number"),
    ({"x": [1]}, "not a number"),
    ({"__class__": 1}, "not a robot field name"),
    ({"a-b": 1}, "not a robot field name"),
])
def test_bad_inputs_are_refused(data, words):
    with pytest.raises(ValueError, match=words):
        flatten_input(data)


def test_input_robot_without_profile_holds_values_and_names_unset_fields():
    r = InputRobot()
    r.apply({"ball.distance": 1.0, "seen": True})
    r.apply({"seen": False})
    assert (r.ball.distance, r.seen) == (1.0, False)
    with pytest.raises(UnsetFieldError, match="'ball.angle'"):
        r.ball.angle  # noqa: B018
    with pytest.raises(UnsetFieldError, match="'goal'"):
        r.goal  # noqa: B018
    assert getattr(r, "other", "default") == "default"  # still an AttributeError
    with pytest.raises(ValueError, match="is a field"):
        r.set("seen.more", 1)
    with pytest.raises(ValueError, match="holds fields"):
        r.set("ball", 1)


def test_input_robot_with_profile_types_defaults_and_checks():
    r = InputRobot({"seen": "bool", "ball.distance": "float", "count": "int"},
                   {"ball.distance": 10.0})
    assert (r.seen, r.ball.distance, r.count) == (False, 10.0, 0)
    r.apply({"ball.distance": 2, "count": 3})
    assert r.ball.distance == 2.0 and isinstance(r.ball.distance, float)
    for name, value, words in [("seen", 1, "is bool"), ("count", True, "is int"),
                               ("count", 1.5, "is int"), ("nope", 1, "declares no")]:
        with pytest.raises(ValueError, match=words):
            r.set(name, value)
    assert "seen=False" in repr(r)


def test_input_robot_for_profile_starts_at_the_profile_defaults():
    from fsc.platform import load_profile

    r = InputRobot.for_profile(load_profile("soccer"))
    assert r.ball.distance == 10.0  # soccer's declared default, not the type's 0.0
    with pytest.raises(ValueError, match="declares no"):
        r.set("nope", 1)
    untyped = InputRobot.for_profile(None)
    untyped.set("nope", 1)  # no platform: any dotted name is accepted
    with pytest.raises(UnsetFieldError):
        _ = untyped.ball
