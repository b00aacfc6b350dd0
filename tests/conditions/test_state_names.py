"""``state.time`` and ``state.steps`` (SPEC section 8.1) in the condition language: valid with
or without a platform, typed float and int, translated through the target's own spelling."""

import pytest

from fsc.conditions import analyse_condition, completions, evaluate, to_cpp, to_python
from fsc.conditions.context import ConditionContext
from fsc.conditions.errors import ConditionRuntimeError
from fsc.conditions.translate import uses_state
from fsc.platform import load_profile

CONTEXTS = [ConditionContext.for_design(None, None),
            ConditionContext.for_design(None, load_profile("soccer"))]


@pytest.mark.parametrize("context", CONTEXTS, ids=["no platform", "soccer"])
def test_state_names_are_typed_with_or_without_platform(context):
    assert analyse_condition("state.time >= 0.08", context=context).issues == []
    assert analyse_condition("state.steps % 2 == 1", context=context).issues == []
    assert analyse_condition("state.time", context=context).type == "float"
    steps = analyse_condition("state.steps + 1 > 2", context=context)
    assert steps.issues == []


@pytest.mark.parametrize(("text", "message", "start", "end"), [
    ("state.foo > 1", "unknown name 'state.foo'", 0, 9),
    ("state.time.x > 1", "unknown name 'state.time.x'", 0, 12),
    ("state.time == true", "cannot compare float with bool", 0, 18),
    ("robot.ballknown && state.steps", "'&&' needs bool operands", 19, 30),
])
def test_wrong_uses_are_errors_at_their_place(text, message, start, end):
    issues = analyse_condition(text, context=CONTEXTS[1]).issues
    assert issues and issues[0].is_error and message in issues[0].message
    assert (issues[0].start, issues[0].end) == (start, end)


def test_translators_use_the_targets_spelling():
    context = CONTEXTS[1]
    expr = analyse_condition("state.time * 2 >= 0.08 || state.steps > 3",
                             context=context).expr
    assert expr is not None and uses_state(expr)
    assert to_python(expr, context) == "state.time * 2 >= 0.08 or state.steps > 3"
    assert to_cpp(expr, context) == "state.time * 2 >= 0.08 || state.steps > 3"
    assert to_python(expr, context, state_names={"time": "now - t0", "steps": "k"}) == \
        "(now - t0) * 2 >= 0.08 or k > 3"
    plain = analyse_condition("robot.ballknown", context=context).expr
    assert not uses_state(plain)


def test_evaluate_reads_the_given_clock():
    context = CONTEXTS[0]
    expr = analyse_condition("state.time >= 0.08 && state.steps == 8", context=context).expr
    assert evaluate(expr, {}, context, state={"time": 0.08, "steps": 8}) is True
    assert evaluate(expr, {}, context, state={"time": 0.07, "steps": 8}) is False
    with pytest.raises(ConditionRuntimeError, match="no state clock"):
        evaluate(expr, {}, context)


def test_completion_offers_the_state_names():
    labels = [c.label for c in completions("state.", context=CONTEXTS[1])]
    assert labels == ["time", "steps", "done", "aborted"]
    assert "state" in [c.label for c in completions("sta", context=CONTEXTS[1])]
